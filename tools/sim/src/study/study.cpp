#include "isa/sim/study.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "csv.hpp"
#include "execution.hpp"
#include "experiments.hpp"
#include "isa/plant/parameter_file.hpp"
#include "isa/sim/parallel.hpp"
#include "summary.hpp"

namespace isa::sim {
namespace {

namespace fs = std::filesystem;
constexpr int kTraceDecimation = 5;  // 2 kHz in the plot CSVs

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out || !(out << text)) throw std::runtime_error(path.string() + ": cannot write the file");
}

std::string command_line(const StudyOptions& o) {
  std::string c = "isa-sim study --out " + o.out_dir;
  if (o.quick) c += " --quick";
  if (!o.plant_params_file.empty()) c += " --params " + o.plant_params_file;
  return c;
}

}  // namespace

int run_study(const StudyOptions& o) {
  const fs::path out = o.out_dir;
  fs::create_directories(out);
  study::Context context;
  context.plant_params_file = o.plant_params_file;
  context.quick = o.quick;
  const std::string params_path =
      o.plant_params_file.empty() ? plant::default_plant_param_path() : o.plant_params_file;
  context.nominal = plant::load_plant_params(params_path);
  std::cout << "isa-sim study" << (o.quick ? " --quick" : "") << ": parameters " << params_path
            << ", " << default_worker_count() << " workers\n";

  const std::vector<study::Experiment> table = study::experiments(context);
  const std::vector<study::Job> jobs = study::jobs(table, context);
  const std::vector<study::Search> searches = study::searches(context);
  std::cout << "  " << jobs.size() << " runs, " << searches.size() << " stability searches ...\n"
            << std::flush;
  const study::Results results = study::execute(jobs, searches, context, kTraceDecimation);
  std::cout << "  simulations done in " << results.simulation_wall_time_s << " s ("
            << results.total_runs << " runs)\n";

  study::write_csvs(out, table, results, context);
  const nlohmann::json summary =
      study::summarize(context, {command_line(o), params_path, ISA_GIT_REVISION}, results);
  const std::string text = summary.dump(2) + "\n";
  write_text(out / "summary.json", text);
  if (!o.json_path.empty()) write_text(o.json_path, text);
  // The report from the file just written, so it can show nothing the summary lacks.
  const int status =
      render_report_file((out / "summary.json").string(), (out / "report.md").string());
  std::cout << "  report: " << (out / "report.md").string() << "\n";
  return status;
}

int render_report_file(const std::string& summary_path, const std::string& report_path) {
  std::ifstream in(summary_path);
  if (!in) throw std::runtime_error(summary_path + ": cannot open the file");
  const nlohmann::json summary = nlohmann::json::parse(in);
  write_text(report_path, render_report(summary));
  return 0;
}

}  // namespace isa::sim
