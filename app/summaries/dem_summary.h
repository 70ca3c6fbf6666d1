#pragma once
// dem-summary.json of `roche dem`, kept up to date while the protocol runs (rewritten after
// every orbit, so a killed run leaves a readable summary): the inputs, the rubble pile as built,
// the progress, and at the end the stripping and disruption distances.
#include "app/case_system.h"
#include "app/json.h"
#include "dem/checkpoint.h"
#include "dem/dem_parameters.h"
#include "dem/protocol_state.h"
#include "dem/rubble_pile.h"
#include "dem/step_profile.h"

#include <filesystem>
#include <vector>

namespace roche::app {

class DemSummary {
public:
  /// The run's header: body, pile and protocol inputs, the pile as built; not complete.
  DemSummary(const CaseSystem &system, const dem::DemParameters &parameters,
             const dem::RubblePile &pile, double body_volume, std::size_t n_particles, bool resumed,
             bool pile_loaded, int threads);

  /// A resumed run: the progress its checkpoint carries.
  void restore(const dem::ProtocolResult &result);
  /// After an orbit (initial_mass: the pile's at the start).
  void record_orbit(const dem::OrbitRecord &record, double initial_mass);
  /// The first loss, when its snapshot is taken at distance d [m].
  void record_first_loss(double distance);
  /// The protocol's end: distances, times, stop reason and where the time went.
  void finish(const dem::ProtocolResult &result, const dem::StepProfile &profile);

  /// Writes the summary with the wall time summed over `segments` (the earlier invocations up
  /// to their last checkpoint, and this one).
  void write(const std::filesystem::path &file, const std::vector<dem::RunSegment> &segments);

  const Json &json() const { return summary_; }

private:
  double R1_;
  Json summary_;
};

} // namespace roche::app
