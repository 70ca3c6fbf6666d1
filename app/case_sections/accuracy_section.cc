// The `Accuracy` section of a case file (declared by app/accuracy_target.h): a tolerance on the
// failure distances from which `roche run` and `roche solve` choose element degree and mesh
// size.
#include "app/accuracy_target.h"
#include "app/case_parameters.h"

static roche::app::CaseSectionRegistrar
    accuracy_section(65, "Accuracy", &roche::app::AccuracyParameters::declare_parameters);
