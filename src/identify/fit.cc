#include "pourplan/identify/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/common/svg_plot.h"

namespace pourplan::identify {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

scene::ModelQuality Assess(const model::ModelCoefficients& m, const std::vector<model::PourSample>& training,
                           const std::vector<const PourResult*>& held,
                           const std::vector<const PourResult*>& stop,
                           const geometry::ContainerTables& tables) {
  scene::ModelQuality q;
  q.training = model::EvaluateSpeed(m, training, &tables);
  if (!held.empty()) {
    std::vector<model::PourSample> all;
    for (const auto* p : held) all.insert(all.end(), p->samples.begin(), p->samples.end());
    const ReplayErrors e = Replay(tables, m, held);
    q.held_out = model::EvaluateSpeed(m, all, &tables);
    q.held_out_max_volume_error = e.max_volume_error;
    // Over every held-out pour (one without samples counts as 0), as before.
    q.held_out_mean_volume_error = e.mean_volume_error * e.pours / static_cast<double>(held.size());
  }
  const ReplayErrors s = Replay(tables, m, stop);
  if (s.pours > 0) {
    q.stop_test = scene::ModelQuality::StopTest{s.pours, s.max_volume_error, s.max_final_volume_error,
                                                s.mean_final_volume_error};
  }
  return q;
}

// K-fold cross-validation of `form` over the training pours: each fold is replayed with the
// model refitted on the other folds. Leaves the quality's cross-validation unset when there
// are fewer than 2 pours per fold or a fold's fit has too few outflow samples (InputError
// from FitModel).
void CrossValidate(model::ModelForm form, model::LagOrder lag, const std::vector<const PourResult*>& pours,
                   const geometry::ContainerTables& tables, scene::ModelQuality* q) {
  const int k = kCrossValidationFolds;
  if (static_cast<int>(pours.size()) < 2 * k) return;
  double worst = 0.0, sum = 0.0;
  int replayed = 0;
  for (int fold = 0; fold < k; ++fold) {
    std::vector<model::PourSample> fit;
    std::vector<const PourResult*> test;
    for (std::size_t r = 0; r < pours.size(); ++r) {
      if (static_cast<int>(r % k) != fold) {
        fit.insert(fit.end(), pours[r]->samples.begin(), pours[r]->samples.end());
      } else {
        test.push_back(pours[r]);
      }
    }
    model::ModelCoefficients m;
    try {
      m = model::FitModel(fit, form, &tables, nullptr, lag);
    } catch (const InputError&) {
      return;
    }
    const ReplayErrors e = Replay(tables, m, test);
    worst = std::max(worst, e.max_volume_error);
    sum += e.mean_volume_error * e.pours;
    replayed += e.pours;
  }
  if (replayed == 0) return;
  q->cross_validation_folds = k;
  q->cross_validation_max_volume_error = worst;
  q->cross_validation_mean_volume_error = sum / replayed;
}

}  // namespace

ReplayErrors Replay(const geometry::ContainerTables& tables, const model::ModelCoefficients& m,
                    const std::vector<const PourResult*>& pours) {
  ReplayErrors e;
  for (const auto* p : pours) {
    if (p->samples.empty()) continue;
    const model::VolumeReplay r = model::ReplayVolume(tables, m, p->samples);
    PourReplayError one;
    one.spec = p->spec;
    const double vol0 = p->samples.front().vol_before;
    double previous = 0.0;  // every recorded pour starts upright
    for (std::size_t i = 0; i < r.time.size(); ++i) {
      const model::PourSample& s = p->samples[i];
      if (s.dt > 0) one.peak_rate = std::max(one.peak_rate, std::abs(s.theta - previous) / s.dt);
      previous = s.theta;
      const double error = vol0 > 0 ? (r.predicted[i] - r.simulated[i]) / vol0 : 0.0;
      if (std::abs(error) > std::abs(one.volume_error)) {
        one.volume_error = error;
        one.volume_error_seconds = r.time[i];
      }
    }
    one.final_volume_error = -r.poured_error_fraction;
    e.max_volume_error = std::max(e.max_volume_error, std::abs(one.volume_error));
    e.mean_volume_error += std::abs(one.volume_error);
    e.max_final_volume_error = std::max(e.max_final_volume_error, std::abs(one.final_volume_error));
    e.mean_final_volume_error += std::abs(one.final_volume_error);
    e.per_pour.push_back(std::move(one));
  }
  e.pours = static_cast<int>(e.per_pour.size());
  if (e.pours > 0) {
    e.mean_volume_error /= e.pours;
    e.mean_final_volume_error /= e.pours;
  }
  return e;
}

scene::ModelFile FitModelFile(const SampleSet& set, const FitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const geometry::Container container(set.container);
  const geometry::ContainerTables tables = geometry::ContainerTables::Build(container);
  std::vector<model::PourSample> training;
  std::vector<const PourResult*> held, training_pours, stop;
  for (const auto& p : set.pours) {
    if (model::IsHeldOut(p.spec.index, options.held_out)) {
      held.push_back(&p);
    } else {
      training.insert(training.end(), p.samples.begin(), p.samples.end());
      training_pours.push_back(&p);
    }
  }
  for (const auto& p : set.stop_test) stop.push_back(&p);
  scene::ModelFile m;
  std::string lag_note;
  m.container_name = set.container.name;
  m.container_hash = set.container_hash;
  m.liquid = set.liquid;
  m.dx = set.dx;
  m.runs = static_cast<int>(set.pours.size());
  m.runs_requested = options.runs_requested > 0 ? options.runs_requested : set.runs;
  m.held_out_runs = static_cast<int>(held.size());
  m.seed = set.seed;
  for (const auto& p : set.pours) {
    m.samples += static_cast<int>(p.samples.size());
    for (const auto& s : p.samples) m.outflow_samples += model::IsOutflowSample(s);
  }
  for (model::ModelForm f : scene::kModelForms) {
    scene::FittedForm& form = m.Form(f);
    // The lagged form's order of lag is chosen as the form is, by the held-out pours'
    // volume error: Akaike's criterion on the training pours preferred a second-order lag
    // on draw-2 samples whose held-out pours it replays worse (docs/identify.md). Without
    // held-out pours, Akaike's criterion chooses.
    model::LagOrder lag = model::LagOrder::kAkaike;
    if (f == model::ModelForm::kLagged && !held.empty()) {
      std::string tried;
      double best = std::numeric_limits<double>::infinity();
      for (model::LagOrder order : {model::LagOrder::kFirst, model::LagOrder::kSecond}) {
        const model::ModelCoefficients c = model::FitModel(training, f, &tables, nullptr, order);
        const scene::ModelQuality q = Assess(c, training, held, stop, tables);
        const double err = q.held_out_max_volume_error.value_or(kNaN);
        tried += std::string(tried.empty() ? "" : ", ") +
                 (order == model::LagOrder::kFirst ? "first-order " : "second-order ") +
                 FormatNumber(std::round(1000 * err) / 10) + " %";
        if (lag == model::LagOrder::kAkaike || err < best) {  // the first always, then the better
          best = err;
          lag = order;
          form.coefficients = c;
          form.quality = q;
        }
      }
      lag_note = "lagged form: the " + std::string(lag == model::LagOrder::kFirst ? "first" : "second") +
                 "-order lag, chosen by the held-out pours' largest volume error (" + tried + ")";
    } else {
      form.coefficients = model::FitModel(training, f, &tables);
      form.quality = Assess(form.coefficients, training, held, stop, tables);
    }
    CrossValidate(f, lag, training_pours, tables, &form.quality);
  }
  // The planner uses the form asked for, or else the one that predicts the held-out volumes
  // best (the paper's when nothing was held out); all stay in the file. The stop test is
  // never used to choose: it stays a test.
  m.use = model::ModelForm::kPaper;
  for (model::ModelForm f : scene::kModelForms) {
    const scene::ModelQuality& q = m.Form(f).quality;
    if (q.held_out && *q.held_out_max_volume_error < *m.Form(m.use).quality.held_out_max_volume_error)
      m.use = f;
  }
  if (options.use) m.use = *options.use;
  m.command = set.command;
  m.wall_seconds = options.wall_seconds_before +
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (m.runs < 127)
    m.note = "made from " + std::to_string(m.runs) + " pours, fewer than the paper's and the default 127";
  if (held.empty())
    m.note += std::string(m.note.empty() ? "" : "; ") + "no pour held out: no held-out errors";
  if (!lag_note.empty()) m.note += std::string(m.note.empty() ? "" : "; ") + lag_note;
  std::string reruns;
  for (const auto* list : {&set.pours, &set.stop_test}) {
    for (const auto& p : *list) {
      if (p.spec.jitter_seed == 1) continue;
      reruns += std::string(reruns.empty() ? "" : ", ") + (list == &set.stop_test ? "stop-test " : "") +
                std::to_string(p.spec.index);
    }
  }
  if (!reruns.empty())
    m.note += std::string(m.note.empty() ? "" : "; ") + "pours " + reruns +
              " rerun with another particle jitter after their simulation blew up";
  if (set.draw < kPourDrawVersion)
    m.note += std::string(m.note.empty() ? "" : "; ") + "training pours of draw " + std::to_string(set.draw) +
              " (no stop pours)";
  return m;
}

const PourResult* FirstHeldOutPour(const SampleSet& set, double held_out) {
  for (const auto& p : set.pours)
    if (model::IsHeldOut(p.spec.index, held_out) && !p.samples.empty()) return &p;
  return nullptr;
}

std::vector<std::string> PourPlotNames() {
  return {"error_speed.svg", "error_state.svg", "synthesis_volume.svg"};
}

void WritePourPlots(const std::filesystem::path& dir, const PourResult& pour, const std::string& which,
                    const geometry::ContainerTables& tables, const model::ModelCoefficients& m) {
  EnsureDirectory(dir);
  const std::vector<std::string> names = PourPlotNames();
  std::vector<double> t, v_meas, v_model, bern, theta, theta_liquid, dh, dh_dyn;
  const std::vector<model::SpeedPrediction> predicted = model::PredictSpeeds(m, pour.samples, &tables);
  for (std::size_t i = 0; i < pour.samples.size(); ++i) {
    const model::PourSample& s = pour.samples[i];
    t.push_back(s.time);
    v_meas.push_back(model::IsOutflowSample(s) ? s.v_out : kNaN);
    v_model.push_back(predicted[i].v_out);
    bern.push_back(s.area > 0 ? model::BernoulliSpeed(s.dh_table) : kNaN);
    theta.push_back(s.theta * 180 / kPi);
    theta_liquid.push_back(predicted[i].theta_liquid * 180 / kPi);
    dh.push_back(1e3 * s.dh_table);
    dh_dyn.push_back(1e3 * s.dh_dynamic);
  }
  LinePlot speed{"Outflow speed, " + which,
                 "time [s]",
                 "speed [m/s]",
                 {{"v_out simulated", t, v_meas, true},
                  {"g(theta, vol)", t, v_model, false},
                  {"sqrt(2 g dh)", t, bern, false}}};
  WriteFileAtomically(dir / names[0], RenderLinePlotSvg(speed));
  LinePlot state{"Tilt and head, " + which,
                 "time [s]",
                 "theta [deg] / dh [mm]",
                 {{"theta [deg]", t, theta, false},
                  {"theta seen by the liquid [deg]", t, theta_liquid, false},
                  {"dh tables [mm]", t, dh, false},
                  {"dh dynamic [mm]", t, dh_dyn, false}}};
  WriteFileAtomically(dir / names[1], RenderLinePlotSvg(state));
  const model::VolumeReplay r = model::ReplayVolume(tables, m, pour.samples);
  std::vector<double> sim_ml, pred_ml;
  for (double v : r.simulated) sim_ml.push_back(1e6 * v);
  for (double v : r.predicted) pred_ml.push_back(1e6 * v);
  LinePlot volume{"Volume in the cup, " + which,
                  "time [s]",
                  "volume [ml]",
                  {{"simulated", r.time, sim_ml, false}, {"predicted (Eq. Pred)", r.time, pred_ml, false}}};
  WriteFileAtomically(dir / names[2], RenderLinePlotSvg(volume));
}

}  // namespace pourplan::identify
