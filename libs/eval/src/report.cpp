#include "dtrrt/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace dtrrt::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string csvNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt("%.6g", v);
}

std::string csvOptional(const std::optional<double>& v) {
  return v ? csvNumber(*v) : std::string();
}

std::string csvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

double orInf(double v) {
  return std::isfinite(v) ? v : kInf;
}

std::string row(const std::string& planner, const char* name, const Summary& s, const std::string& extra) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-7s %-18s %4zu %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f  %s\n", planner.c_str(),
                name, s.count, s.mean, s.stddev, s.median, s.p95, s.min, s.max, extra.c_str());
  return buf;
}

std::string ratio(double num, double den) {
  if (std::isnan(num) || std::isnan(den) || den == 0.0) return "  n/a";
  if (std::isinf(num)) return "  inf";
  return fmt("%5.2f", num / den);
}

std::string plannerBlock(const PlannerSummary& p) {
  const std::string over = std::to_string(p.overTime) + " of " + std::to_string(p.runs);
  std::string out = row(p.planner, "plan time (s)", p.planTime, over);
  out += row("", "plan CPU time (s)", p.planCpu, "");
  out += row("", "travel (s)", p.travel, "");
  if (p.travelAt100ms)
    out += row("", "travel@100ms (s)", *p.travelAt100ms, std::to_string(p.solvedAt100ms) + " solved");
  if (p.travelAt1s) out += row("", "travel@1s (s)", *p.travelAt1s, std::to_string(p.solvedAt1s) + " solved");
  return out;
}

bool headingAware(const LowerBound& lb) {
  return !std::isnan(lb.headingTime);
}

/// "lower bound: path L m -> T s (...)", then with the heading-aware bound "; heading-aware -> H s; used:
/// max s".
std::string lowerBoundLine(const LowerBound& lb) {
  if (lb.status != LowerBoundStatus::Ok) return std::string("lower bound: ") + toString(lb.status) + "\n";
  const bool heading = headingAware(lb);
  std::string out = "lower bound: path " + fmt("%.3f", lb.length) + " m -> " +
                    fmt("%.3f", heading ? lb.pathTime : lb.time) + " s (" + std::to_string(lb.path.size()) +
                    " vertices, " + std::to_string(lb.expanded) + " expansions)";
  if (heading) {
    out += "; heading-aware -> " + fmt("%.3f", lb.headingTime) + " s; used: max -> " + fmt("%.3f", lb.time) +
           " s";
  }
  return out + "\n";
}

std::string ratioBlock(const std::vector<PlannerSummary>& planners, const std::string& title, double lb) {
  std::string out = title + " (all runs, unsolved = inf):\n";
  for (const PlannerSummary& p : planners) {
    out += "  " + p.planner + ": travel " + ratio(p.medianTravelAll, lb);
    if (p.travelAt100ms) out += "   @100ms " + ratio(p.medianAt100msAll, lb);
    if (p.travelAt1s) out += "   @1s " + ratio(p.medianAt1sAll, lb);
    out += "\n";
  }
  return out;
}

std::string ratioLines(const ScenarioReport& r) {
  const bool ok = r.lowerBound.status == LowerBoundStatus::Ok;
  const bool heading = headingAware(r.lowerBound);
  // The targets are judged on the tighter bound (time); the path-only row keeps the earlier figures
  // comparable.
  std::string out = ratioBlock(
      r.planners,
      heading ? "median travel / lower bound = max(path, heading-aware)" : "median travel / lower bound",
      ok ? r.lowerBound.time : Summary::kNaN);
  if (heading) {
    out += ratioBlock(r.planners, "median travel / path-only lower bound",
                      ok ? r.lowerBound.pathTime : Summary::kNaN);
  }
  const PlannerSummary* dt = nullptr;
  const PlannerSummary* rrt = nullptr;
  for (const PlannerSummary& p : r.planners) (p.planner == "rrt" ? rrt : dt) = &p;
  if (dt == nullptr || rrt == nullptr || dt == rrt) return out;
  out += "DT-RRT / RRT (medians over solved runs): plan time " +
         ratio(dt->planTime.median, rrt->planTime.median);
  out += "   plan CPU time " + ratio(dt->planCpu.median, rrt->planCpu.median);
  out += "   travel " + ratio(dt->travel.median, rrt->travel.median);
  out += "   (all runs, unsolved = inf: travel " + ratio(dt->medianTravelAll, rrt->medianTravelAll) + ")\n";
  return out;
}

}  // namespace

PlannerSummary summarizeRuns(const std::vector<RunRecord>& runs, double timeLimitS, bool cpuClock) {
  PlannerSummary s;
  if (!runs.empty()) s.planner = runs.front().planner;
  s.runs = runs.size();
  std::vector<double> plan, cpu, travel, at100, at1, travelAll, at100All, at1All;
  bool has100 = false, has1 = false;
  for (const RunRecord& r : runs) {
    s.solved += r.solved ? 1 : 0;
    plan.push_back(r.solved ? r.planTimeS : kInf);
    cpu.push_back(r.solved ? r.planCpuS : kInf);
    travel.push_back(r.solved ? r.travelTimeS : kInf);
    if (r.travelAt100ms) has100 = true, at100.push_back(orInf(*r.travelAt100ms));
    if (r.travelAt1s) has1 = true, at1.push_back(orInf(*r.travelAt1s));
  }
  s.overTime = countOverTime(cpuClock ? cpu : plan, timeLimitS);
  s.planTime = summarize(plan);
  s.planCpu = summarize(cpu);
  s.travel = summarize(travel);
  s.medianTravelAll = percentile(travel, 50.0);
  if (has100) {
    s.travelAt100ms = summarize(at100);
    s.solvedAt100ms = s.travelAt100ms->count;
    s.medianAt100msAll = percentile(at100, 50.0);
  }
  if (has1) {
    s.travelAt1s = summarize(at1);
    s.solvedAt1s = s.travelAt1s->count;
    s.medianAt1sAll = percentile(at1, 50.0);
  }
  return s;
}

std::string formatReport(const ScenarioReport& r) {
  std::string out = "=== " + r.scenario + ": " + r.setup + "\n" + lowerBoundLine(r.lowerBound);
  char head[256];
  std::snprintf(head, sizeof head, "%-7s %-18s %4s %9s %9s %9s %9s %9s %9s  %s\n", "planner", "", "n", "mean",
                "std", "median", "p95", "min", "max", "over-time");
  out += head;
  for (const PlannerSummary& p : r.planners) out += plannerBlock(p);
  if (!r.overTimeNote.empty()) out += "over-time: " + r.overTimeNote + "\n";
  return out + ratioLines(r);
}

std::string csvHeader() {
  return "scenario,planner,seed,solved,plan_time_s,travel_time_s,travel_at_100ms_s,travel_at_1s_s,iterations,"
         "workspace_nodes,state_nodes";
}

std::string csvRow(const std::string& scenario, const RunRecord& r) {
  return csvText(scenario) + "," + csvText(r.planner) + "," + std::to_string(r.seed) + "," +
         (r.solved ? "1" : "0") + "," + csvNumber(r.planTimeS) + "," + csvNumber(r.travelTimeS) + "," +
         csvOptional(r.travelAt100ms) + "," + csvOptional(r.travelAt1s) + "," + std::to_string(r.iterations) +
         "," + std::to_string(r.workspaceNodes) + "," + std::to_string(r.stateNodes);
}

}  // namespace dtrrt::eval
