#include "pourplan/scene/report_html.h"

#include <cmath>
#include <cstdio>

#include "pourplan/common/svg_plot.h"

namespace pourplan::scene {
namespace {

// An SVG document without its XML declaration, to sit inline in the page.
std::string Inline(const std::string& svg) {
  const auto at = svg.find("<svg");
  return at == std::string::npos ? svg : svg.substr(at);
}

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + Inline(svg) + "<figcaption>" + XmlEscape(caption) + "</figcaption></figure>\n";
}

}  // namespace

std::string ValidationHtmlReport(const Scene& scene, const LoadedPlan& plan, const ValidationReport& r,
                                 double planning_seconds, const std::string& viewer_link,
                                 const std::string& viewer_note) {
  std::string figures;
  // The cup's tilt: the plan's waypoints and the replay's samples.
  {
    LinePlot p{"The cup's tilt", "t [s]", "theta [deg]", {}};
    PlotSeries replay{"replayed (forward kinematics)", {}, {}, false};
    for (const auto& s : r.series) {
      replay.x.push_back(s.t);
      replay.y.push_back(s.theta_rad * 180 / M_PI);
    }
    p.series.push_back(replay);
    if (plan.predicted_theta_rad.size() == plan.times_s.size()) {
      PlotSeries way{"plan's waypoints", plan.times_s, {}, true};
      for (double t : plan.predicted_theta_rad) way.y.push_back(t * 180 / M_PI);
      p.series.push_back(way);
    }
    figures += Figure(RenderLinePlotSvg(p), "The cup's tilt over the motion and the settling after it.");
  }
  // Volume in the cup, predicted and simulated, and what reached the target.
  {
    LinePlot p{"Liquid in the cup and in the target", "t [s]", "share of the liquid", {}};
    PlotSeries sim{"in the cup, simulated", {}, {}, false},
        pred{"in the cup, predicted (reduced model)", {}, {}, false},
        target{"in the target, simulated", {}, {}, false};
    for (const auto& s : r.series) {
      sim.x.push_back(s.t);
      sim.y.push_back(s.simulated_in_source);
      pred.x.push_back(s.t);
      pred.y.push_back(s.predicted_in_source);
      target.x.push_back(s.t);
      target.y.push_back(s.in_target);
    }
    p.series = {sim, pred, target};
    char cap[200];
    std::snprintf(cap, sizeof cap,
                  "Largest difference between the predicted and the simulated volume: %.1f %% of the fill.",
                  100 * r.max_volume_error);
    figures += Figure(RenderLinePlotSvg(p), cap);
  }
  // Where the stream lands on the target's opening (its frame, seen from above).
  {
    const double rim = scene.target.container->lip_radius();
    LinePlot p{"Where the liquid enters the target", "x [m] (target frame)", "y [m]", {}};
    PlotSeries circle{"the target's rim", {}, {}, false};
    for (int k = 0; k <= 72; ++k) {
      circle.x.push_back(rim * std::cos(k * M_PI / 36));
      circle.y.push_back(rim * std::sin(k * M_PI / 36));
    }
    p.series.push_back(circle);
    PlotSeries sim{"simulated particles entering", {}, {}, true};
    for (const auto& xy : r.landing_xy) {
      sim.x.push_back(xy.x());
      sim.y.push_back(xy.y());
    }
    if (!sim.x.empty()) p.series.push_back(sim);
    const Eigen::Isometry3d inverse = scene.target.pose.ToIsometry().inverse();
    PlotSeries pred{"predicted stream landing (per waypoint)", {}, {}, true};
    for (const auto& w : plan.predicted_landing_m) {
      if (!std::isfinite(w.x())) continue;
      const Eigen::Vector3d l = inverse * w;
      pred.x.push_back(l.x());
      pred.y.push_back(l.y());
    }
    if (!pred.x.empty()) p.series.push_back(pred);
    figures += Figure(RenderLinePlotSvg(p), "Landing points on the target's opening, seen from above.");
  }
  if (!plan.iteration_merit.empty()) {
    LinePlot p{"SQP merit per iteration", "iteration", "log10 merit", {}};
    PlotSeries m{"merit", {}, {}, false};
    for (std::size_t i = 0; i < plan.iteration_merit.size(); ++i) {
      m.x.push_back(static_cast<double>(i + 1));
      m.y.push_back(plan.iteration_merit[i] > 0 ? std::log10(plan.iteration_merit[i]) : std::nan(""));
    }
    p.series.push_back(m);
    figures += Figure(RenderLinePlotSvg(p),
                      "The planner's merit (cost plus penalised violation) per SQP iteration.");
  }
  std::string spill;
  for (const auto& s : r.spilled) {
    char row[200];
    std::snprintf(row, sizeof row, "<tr><td>%s</td><td>%.2f %%</td></tr>", XmlEscape(s.where).c_str(),
                  100 * s.fraction);
    spill += row;
  }
  char head[2048];
  std::snprintf(head, sizeof head,
                "<table class=\"numbers\">"
                "<tr><th>quality (in the target)</th><td><b>%.1f %%</b></td></tr>"
                "<tr><th>spilled</th><td>%.1f %%</td></tr>"
                "<tr><th>left in the cup</th><td>%.1f %%</td></tr>"
                "<tr><th>still in flight</th><td>%.1f %%</td></tr>"
                "<tr><th>predicted by the plan</th><td>%.1f %%</td></tr>"
                "<tr><th>planning</th><td>%.3f s</td></tr>"
                "<tr><th>validation</th><td>%.1f s (%d particles, dx %.1f mm, %.2f s simulated)</td></tr>"
                "</table>",
                100 * r.fraction_in_target, 100 * r.fraction_spilled, 100 * r.fraction_in_source,
                100 * r.fraction_in_flight, 100 * r.predicted_in_target, planning_seconds,
                r.validation_seconds, r.particles_total, r.dx_m * 1e3, r.simulated_seconds);
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>pourplan: " +
      XmlEscape(scene.name) +
      "</title>\n<style>body{font-family:sans-serif;max-width:980px;margin:2em auto;color:#222}"
      "table{border-collapse:collapse;margin:1em 0}th,td{padding:4px 10px;border-bottom:1px solid #ddd;"
      "text-align:left}figure{margin:1.5em "
      "0}figcaption{color:#555;font-size:90%}svg{max-width:100%;height:auto}"
      "</style></head><body>\n<h1>Pour plan for scene '" +
      XmlEscape(scene.name) + "', validated in the full simulator</h1>\n";
  if (!viewer_link.empty())
    html += "<p><a href=\"" + XmlEscape(viewer_link) +
            "\"><b>Watch the pour in the web viewer</b></a>: the arm, the cup's stream and the simulated "
            "particles over time.</p>\n";
  else if (!viewer_note.empty())
    html += "<p>" + XmlEscape(viewer_note) + "</p>\n";
  html += head;
  if (!spill.empty()) html += "<h2>Where the spilled liquid went</h2><table>" + spill + "</table>\n";
  html += figures +
          "<p>Made by <code>pourplan</code>; the numbers are in the validation report (JSON, "
          "pourplan.validation/1, docs/validation.md).</p>\n</body></html>\n";
  return html;
}

}  // namespace pourplan::scene
