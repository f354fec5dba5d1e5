# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 4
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
    coefficients: {a: 0.1205359641, b: 2.084427817, c: -1.4220106, d: 3.165370306, e: -10.16670144, f: 9.185134184, sw: -5.548885246, sw2: 4.961091457, s2w: 4.4783384}
    discharge: 0.5360490386
    discharge_tilt: -0.8107687074
    discharge_lead: 0.667275172
    spin_head: 1
    slosh_frequency: 11.85036831
    slosh_damping: 0.5296500242
    lag_seconds: 0
    training:
      samples: 10558
      r2: 0.8618770055
      v_out_rmse_m_s: 0.05293424004
      v_out_relative_rmse: 0.08530475403
    held_out:
      samples: 2859
      r2: 0.8652734698
      v_out_rmse_m_s: 0.05193386989
      v_out_relative_rmse: 0.08496946866
      max_volume_error: 0.05927235157
      mean_volume_error: 0.02636978068
    cross_validation: {folds: 4, max_volume_error: 0.054862701, mean_volume_error: 0.02547974287}
command: "pourplan identify cylinder --liquid viscous --runs 127 --dx 0.005 --jobs 2 --samples /tmp/v127/cylinder_viscous_samples.json -o /tmp/v127/cylinder_viscous.yaml --plots /tmp/v127/plots --json (shards merged by: pourplan identify merge /tmp/v127/cylinder_viscous_samples.json -o /tmp/s7/ship2/cylinder_viscous.yaml --plots /tmp/s7/ship2/cylinder_viscous_plots --json)"
wall_seconds: 1442.691888
note: ""
