// certify does not link planners (planners link certify): this must not compile.
#include "vsplan/core/planners/plan.h"
