// `cinemesh report FILE.mcap`: a flight's report from its recording alone
// (recorder/flight_summary.hpp): report.md, metrics.json and topdown.png.

#include "commands.hpp"
#include "report_sections.hpp"

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/topdown_canvas.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/master/director.hpp"
#include "cinemesh/recorder/flight_summary.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>

namespace cinemesh::cli {
namespace {

struct ReportOptions {
  std::filesystem::path file;
  std::filesystem::path out;
};

void draw_topdown(const recorder::FlightSummary& s, const std::filesystem::path& png) {
  AlignedBox bounds{Vec3(1e9, 1e9, 0.0), Vec3(-1e9, -1e9, 1.0)};
  const auto grow = [&](const Vec3& p) {
    bounds.min = bounds.min.cwiseMin(Vec3(p.x(), p.y(), 0.0));
    bounds.max = bounds.max.cwiseMax(Vec3(p.x(), p.y(), 1.0));
  };
  for (const auto& [drone, path] : s.drones) {
    for (const recorder::StatePoint& p : path) grow(p.position);
  }
  for (const Vec3& p : s.actor_path) grow(p);
  if (bounds.min.x() > bounds.max.x()) bounds = AlignedBox{Vec3(-10, -10, 0), Vec3(10, 10, 1)};
  bounds.min -= Vec3(5, 5, 0);
  bounds.max += Vec3(5, 5, 0);
  TopDownCanvas canvas(bounds);
  for (const auto& [drone, path] : s.drones) {
    std::vector<Vec3> points;
    points.reserve(path.size());
    for (const recorder::StatePoint& p : path) points.push_back(p.position);
    canvas.draw_path(points, TopDownCanvas::palette(drone));
    if (!points.empty()) canvas.draw_dot(points.front(), TopDownCanvas::palette(drone));
    canvas.add_legend(fmt::format("drone {} (its own estimate)", drone), TopDownCanvas::palette(drone));
  }
  if (!s.actor_path.empty()) {
    canvas.draw_path(s.actor_path, cv::Scalar(0, 0, 0), 1);
    canvas.add_legend("the actor, as fused", cv::Scalar(0, 0, 0));
  }
  if (s.closest) {
    for (const int drone : {s.closest->first, s.closest->second}) {
      const auto& path = s.drones.at(drone);
      const auto at = std::min_element(path.begin(), path.end(), [&](const auto& a, const auto& b) {
        return std::abs(a.stamp - s.closest->stamp) < std::abs(b.stamp - s.closest->stamp);
      });
      canvas.draw_ring(at->position, cv::Scalar(0, 0, 255), 8);
    }
    canvas.add_legend(fmt::format("closest pair: {:.2f} m", s.closest->surface_m), cv::Scalar(0, 0, 255));
  }
  canvas.set_title("The flight as recorded: every drone's own state estimate");
  canvas.save(png);
}

void write_markdown(const std::filesystem::path& dir, const std::filesystem::path& file, const recorder::FlightSummary& s,
                    const nlohmann::json& m) {
  std::ofstream r(dir / "report.md");
  r << "# cinemesh report: " << file.filename().string() << ", " << s.drones.size() << " drones (from the recording)\n\n";
  if (!s.file.complete) {
    r << "**The recording is incomplete** (" << s.file.stopped << "): this report covers its " << s.file.chunks
      << " whole chunks.\n\n";
  }
  r << "![flown paths](topdown.png)\n\n| figure | value |\n|---|---|\n";
  const auto row = [&](const std::string& label, const std::string& value) { r << "| " << label << " | " << value << " |\n"; };
  const auto latency = [&](const nlohmann::json& j) {
    return j.is_object() ? fmt::format("p50 {:.2f} ms, p99 {:.2f} ms", j.value("p50", 0.0), j.value("p99", 0.0)) : std::string("-");
  };
  const nlohmann::json& rec = m["recording"];
  row("recorded", fmt::format("{} samples, {:.1f} MB of CDR ({:.1f} MB camera previews), {} channels", rec.value("samples", 0),
                              rec.value("cdr_bytes", 0) / 1e6, rec.value("camera_bytes", 0) / 1e6, s.channels.size()));
  row("flight clock", fmt::format("{:.2f} s to {:.2f} s", s.flight_start_s, s.flight_end_s));
  row("closest drone pair (surfaces, own estimates)",
      s.closest ? fmt::format("{:.2f} m (drones {} and {}, t {:.2f} s)", s.closest->surface_m, s.closest->first, s.closest->second,
                              s.closest->stamp)
                : std::string("- (never two airborne)"));
  if (s.truth) {
    const nlohmann::json& t = m["truth"];
    const auto metres = [&](const char* key) {
      return t[key].is_number() ? fmt::format("{:.3f} m", t[key].get<double>()) : std::string("-");
    };
    row("closest drone pair (surfaces, the bench's truth)", metres("min_drone_drone_m"));
    row("drone state estimates against the truth", fmt::format("RMS {}, at most {} ({} states)", metres("state_error_rms_m"),
                                                                metres("state_error_max_m"), t.value("states_judged", 0)));
    row("the fused actor against her truth (2+ cameras, horizontal)",
        fmt::format("RMS {} ({} fixes)", metres("actor_error_rms_m"), t.value("actor_fixes_judged", 0)));
  }
  row("plans", std::to_string(s.plans));
  row("plan age on arrival at the recorder", latency(m["plan_delivery_ms"]));
  row("actor forecasts (fused)", std::to_string(s.actor_path.size()));
  row("director's cuts", std::to_string(s.cuts.size()));
  std::uint64_t rejected = 0;
  for (const auto& [topic, n] : s.rejected) rejected += n;
  row("samples refused (damaged or out of bounds)", rejected == 0 ? "0" : fmt::format("{} (first: {})", rejected, s.first_rejection));
  write_mission_section(r, m["mission"]);
  if (!s.cuts.empty()) {
    r << "\n## The director's cuts\n\n| from | camera | shot | score | the shot before ended by |\n|---|---|---|---|---|\n";
    for (const msg::DirectorCut& c : s.cuts) {
      const std::optional<ShotType> type = shot_type(c.shot_type);
      const std::optional<CutReason> reason = cut_reason(c.reason);
      r << fmt::format("| {:.2f} s | {} | {} | {:.2f} | {} |\n", c.stamp, c.camera < 0 ? std::string("(end)") : std::to_string(c.camera),
                       type ? to_string(*type) : std::string("-"), c.score, reason ? to_string(*reason) : "?");
    }
  }
  r << "\n## The link, as the recorder received it\n\n| topic | partition | samples | rate | kB | delivery p50 / p99 |\n"
       "|---|---|---|---|---|---|\n";
  for (const nlohmann::json& c : m["link"]) {
    const nlohmann::json& d = c["delivery_ms"];
    r << fmt::format("| {} | {} | {} | {:.1f} Hz | {:.1f} | {} |\n", c.value("topic", "?"), c.value("partition", ""),
                     c.value("samples", 0), c.value("rate_hz", 0.0), c.value("bytes", 0) / 1e3,
                     d.is_object() ? fmt::format("{:.2f} / {:.2f} ms", d.value("p50", 0.0), d.value("p99", 0.0)) : std::string("-"));
  }
}

int report(const ReportOptions& o) {
  const std::filesystem::path dir = o.out.empty() ? o.file.parent_path() / (o.file.stem().string() + "-report") : o.out;
  std::filesystem::create_directories(dir);
  const auto start = std::chrono::steady_clock::now();
  const recorder::FlightSummary summary = recorder::summarize(o.file);
  const nlohmann::json metrics = recorder::summary_metrics(summary);
  std::ofstream(dir / "metrics.json") << metrics.dump(2) << "\n";
  draw_topdown(summary, dir / "topdown.png");
  write_markdown(dir, o.file, summary, metrics);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!summary.file.complete) std::cerr << "report: " << o.file.string() << ": " << summary.file.stopped << "\n";
  std::cout << fmt::format("report: {} samples of {} drones read in {:.2f} s; wrote {}/: report.md, metrics.json, topdown.png\n",
                           summary.file.messages, summary.drones.size(), took, dir.string());
  return 0;
}

}  // namespace

Runner add_report_command(CommandLine& app) {
  auto options = std::make_shared<ReportOptions>();
  CommandLine* cmd = app.add_subcommand("report", "A flight's report from its recording alone (`cinemesh record`'s MCAP file)");
  cmd->add_option("file", options->file, "The recording (FILE.mcap; a file cut short is read up to its last whole chunk)")
      ->required()
      ->check(Check::existing_file());
  cmd->add_option("--out", options->out, "Where to write report.md, metrics.json and topdown.png (default: FILE-report/ beside it)");
  cmd->set_example("cinemesh report out/demo/flight.mcap --out out/demo/from-recording",
              "The figures a recording can tell: the drones' paths and closest approach by their own estimates, the plans\n"
              "and their age, the actor as fused, the mission, the director's cuts and each topic's link figures.");
  return [options] { return report(*options); };
}

}  // namespace cinemesh::cli
