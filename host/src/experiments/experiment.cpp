// Running the experiments and writing their files (experiment.hpp).
#include "tendril/host/experiments/experiment.hpp"

#include <chrono>

#include "tendril/host/analysis/output_files.hpp"
#include "tendril/host/analysis/progress.hpp"
#include "tendril/host/experiments/figures.hpp"
#include "tendril/host/experiments/tables.hpp"

namespace tendril::host::experiments {

namespace {

void append(std::vector<std::string>& to, const std::vector<std::string>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Circle:
      return "circle";
    case Kind::Hold:
      return "hold";
    case Kind::Collision:
      return "collision";
    case Kind::Repeatability:
      return "repeatability";
  }
  return "?";
}

std::optional<std::vector<Kind>> parse_kinds(std::string_view name) {
  const std::vector<Kind> all = {Kind::Circle, Kind::Hold, Kind::Collision, Kind::Repeatability};
  if (name == "all") return all;
  for (Kind k : all)
    if (name == kind_name(k)) return std::vector<Kind>{k};
  return std::nullopt;
}

Results run_experiments(const std::vector<Kind>& kinds, const std::filesystem::path& dir,
                        const RunOptions& options) {
  analysis::prepare_output_dir(dir);
  Results r;
  r.quick = options.quick;
  const auto start = std::chrono::steady_clock::now();
  for (Kind k : kinds) {
    analysis::ProgressBar bar(std::string(kind_name(k)) + " experiment");
    auto progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    switch (k) {
      case Kind::Circle: {
        CircleOptions o;
        o.quick = options.quick;
        o.progress = progress;
        r.circle = run_circle_experiment(o);
        bar.finish();
        append(r.files, write_circle_tables(*r.circle, dir));
        if (options.figures) append(r.files, write_circle_figures(*r.circle, dir));
        break;
      }
      case Kind::Hold: {
        r.hold = run_hold_experiment(HoldOptions{options.quick, progress});
        bar.finish();
        append(r.files, write_hold_tables(*r.hold, dir));
        if (options.figures) append(r.files, write_hold_figures(*r.hold, dir));
        break;
      }
      case Kind::Collision: {
        r.collision = run_collision_experiment(CollisionOptions{options.quick, progress});
        bar.finish();
        append(r.files, write_collision_tables(*r.collision, dir));
        if (options.figures) append(r.files, write_collision_figures(*r.collision, dir));
        break;
      }
      case Kind::Repeatability: {
        RepeatabilityOptions o;
        o.quick = options.quick;
        o.progress = progress;
        r.repeatability = run_repeatability_experiment(o);
        bar.finish();
        append(r.files, write_repeatability_tables(*r.repeatability, dir));
        if (options.figures) append(r.files, write_repeatability_figures(*r.repeatability, dir));
        break;
      }
    }
  }
  r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.files.insert(r.files.begin(), "report.md");
  analysis::write_text_file(dir / "report.md", experiments_report(r, options));
  return r;
}

}  // namespace tendril::host::experiments
