# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 5
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 22704
outflow_samples: 13417
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: -0.4084948743, b: 3.149791704, c: -2.112217661, d: 1.617521142, e: -5.032812498, f: 4.945333049}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10558
      r2: 0.8076967555
      v_out_rmse_m_s: 0.06245928316
      v_out_relative_rmse: 0.1006545817
    held_out:
      samples: 2859
      r2: 0.809707972
      v_out_rmse_m_s: 0.0617212084
      v_out_relative_rmse: 0.1009826207
      max_volume_error: 0.3604904561
      mean_volume_error: 0.2247181271
    cross_validation: {folds: 4, max_volume_error: 0.4755618828, mean_volume_error: 0.2503845129}
  discharge:
    coefficients: {a: -0.4084948743, b: 3.149791704, c: -2.112217661, d: 1.617521142, e: -5.032812498, f: 4.945333049}
    discharge: 0.4620081198
    discharge_tilt: -0.4158795542
    lag_seconds: 0
    training:
      samples: 10558
      r2: 0.8076967555
      v_out_rmse_m_s: 0.06245928316
      v_out_relative_rmse: 0.1006545817
    held_out:
      samples: 2859
      r2: 0.809707972
      v_out_rmse_m_s: 0.0617212084
      v_out_relative_rmse: 0.1009826207
      max_volume_error: 0.07837578287
      mean_volume_error: 0.04114606176
    cross_validation: {folds: 4, max_volume_error: 0.09825811626, mean_volume_error: 0.04076830259}
  lagged:
    coefficients: {a: -0.3142916713, b: 3.284242214, c: -2.340937323, d: 2.662471119, e: -8.825857426, f: 8.297942114, sw: -3.458115011, sw2: 2.841163706, s2w: 2.915363342}
    discharge: 0.3025187088
    discharge_tilt: -3.527893971
    discharge_lead: -1.703519289
    discharge_head: 0.5086103191
    discharge_head_tilt: 2.541036945
    discharge_tilt2: 2.674169587
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.05942113192
    training:
      samples: 10558
      r2: 0.8530825432
      v_out_rmse_m_s: 0.05459343122
      v_out_relative_rmse: 0.08797857905
    held_out:
      samples: 2859
      r2: 0.8653953872
      v_out_rmse_m_s: 0.05191036643
      v_out_relative_rmse: 0.08493101444
      max_volume_error: 0.04112173162
      mean_volume_error: 0.01942068733
    cross_validation: {folds: 4, max_volume_error: 0.06112837257, mean_volume_error: 0.02067636582}
command: "pourplan identify cylinder --liquid viscous --runs 127 --dx 0.005 --jobs 2 --samples /tmp/v127/cylinder_viscous_samples.json -o /tmp/v127/cylinder_viscous.yaml --plots /tmp/v127/plots --json (shards merged by: pourplan identify merge /tmp/v127/cylinder_viscous_samples.json -o /tmp/s8/ship/cylinder_viscous.yaml --plots /tmp/s8/ship/cylinder_viscous_plots --json)"
wall_seconds: 1454.358885
note: ""
