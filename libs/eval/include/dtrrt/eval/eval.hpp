#pragma once
// Everything of dtrrt::eval in one include.
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/report.hpp"
#include "dtrrt/eval/run.hpp"
#include "dtrrt/eval/statistics.hpp"
#include "dtrrt/eval/svg.hpp"
