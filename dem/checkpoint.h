#pragma once
// A DEM run on disk between two orbits, so that a run that was killed, or stopped at its
// wall-clock limit, continues (`roche dem --resume`) exactly as it would have gone on: the
// system's state (particles, the contact list with its spring histories, the stored
// self-gravity field, accelerations, counters, frame), the protocol's loop state and records,
// what the rubble pile was built as (so a resumed run needs neither the pile nor its file) and
// the wall time of each earlier invocation. The full Phobos protocol takes longer than one
// working session on two cores, and a killed run used to lose everything.
//
// In the format of base/binary_archive.h (native byte order: every double read is the double
// written; checksummed; written to a temporary file and renamed, so a kill while writing leaves
// the previous checkpoint). Keyed twice: by the case's parameters (the input key, checked by
// `roche dem --resume` with the name of the first parameter that differs) and, like the pile
// file (dem/pile_io.h), by every derived input that changes the results (the physics key). The
// safety stops (orbit and wall-clock limits), the checkpoint interval and the thread count are
// in neither: they may differ between segments of one run.
#include "dem/integrator.h"
#include "dem/orbit_protocol.h"
#include "dem/protocol_state.h"
#include "dem/rubble_pile.h"

#include <filesystem>
#include <string>
#include <vector>

namespace roche::dem {

/// One invocation of a run (the first, or a --resume).
struct RunSegment {
  double wall = 0;     ///< wall-clock time, up to its last checkpoint [s]
  unsigned orbits = 0; ///< orbits completed in it
};

struct Checkpoint {
  std::string run_id;    ///< of the run that wrote it (kept by every --resume)
  std::string input_key; ///< the case's parameters (app/resume_key.h)
  std::string key;       ///< checkpoint_key() of the inputs (the physics key)
  RubblePile pile;       ///< as built; its particles are not stored (the system's are)
  DemSystem::State system;
  ProtocolState protocol;
  std::vector<RunSegment> segments; ///< every invocation so far, the writing one last
};

void write_checkpoint(const std::filesystem::path &file, const Checkpoint &checkpoint);
/// Throws InputError naming the file if it is missing, not a DEM checkpoint, truncated or
/// malformed.
Checkpoint read_checkpoint(const std::filesystem::path &file);

/// One line naming everything the run's results depend on: the pile's key (pile_key()), the
/// protocol's settings but its limits, and the integrator's (the time step, the maximum time
/// step and the stiffness follow from the pile and are not repeated).
std::string checkpoint_key(const std::string &pile_key, const ProtocolSettings &protocol,
                           const IntegratorSettings &integrator);
/// Empty if the keys are equal; else the first field that differs, as
/// "<field> in the checkpoint, <field> here".
std::string key_mismatch(const std::string &in_checkpoint, const std::string &here);

} // namespace roche::dem
