# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 4
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 22704
outflow_samples: 13370
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: -0.3776060736, b: 3.102644452, c: -2.09679885, d: 1.624094007, e: -5.064393978, f: 5.008414661}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10520
      r2: 0.8116019923
      v_out_rmse_m_s: 0.06226635781
      v_out_relative_rmse: 0.1003367641
    held_out:
      samples: 2850
      r2: 0.812442252
      v_out_rmse_m_s: 0.06166893703
      v_out_relative_rmse: 0.1008073609
      max_volume_error: 0.3585646965
      mean_volume_error: 0.2213834529
    cross_validation: {folds: 4, max_volume_error: 0.4721162243, mean_volume_error: 0.2470873231}
  discharge:
    coefficients: {a: -0.3776060736, b: 3.102644452, c: -2.09679885, d: 1.624094007, e: -5.064393978, f: 5.008414661}
    discharge: 0.4689764609
    discharge_tilt: -0.4360364349
    lag_seconds: 0
    training:
      samples: 10520
      r2: 0.8116019923
      v_out_rmse_m_s: 0.06226635781
      v_out_relative_rmse: 0.1003367641
    held_out:
      samples: 2850
      r2: 0.812442252
      v_out_rmse_m_s: 0.06166893703
      v_out_relative_rmse: 0.1008073609
      max_volume_error: 0.07856023673
      mean_volume_error: 0.04015826683
    cross_validation: {folds: 4, max_volume_error: 0.09871909494, mean_volume_error: 0.03991673582}
  lagged:
    coefficients: {a: 0.09405986465, b: 2.203739606, c: -1.544104237, d: 2.999165834, e: -9.95711341, f: 9.208264538, sw: -5.052323146, sw2: 4.499601197, s2w: 4.207004188}
    discharge: 0.5417117047
    discharge_tilt: -0.8073964621
    discharge_lead: 0.6377972497
    spin_head: 1
    slosh_frequency: 12.3337983
    slosh_damping: 0.5219183417
    lag_seconds: 0
    training:
      samples: 10520
      r2: 0.8666238239
      v_out_rmse_m_s: 0.05239072895
      v_out_relative_rmse: 0.08442305601
    held_out:
      samples: 2850
      r2: 0.8677561709
      v_out_rmse_m_s: 0.05178293544
      v_out_relative_rmse: 0.08464717102
      max_volume_error: 0.05919687387
      mean_volume_error: 0.02587690256
    cross_validation: {folds: 4, max_volume_error: 0.05249896742, mean_volume_error: 0.0253769285}
command: "pourplan identify cylinder --liquid water --runs 127 --dx 0.005 --jobs 2 --samples /tmp/m127b/cylinder_water_samples.json -o /tmp/m127b/cylinder_water.yaml --plots /tmp/m127b/cylinder_water_plots --json (shards merged by: pourplan identify merge /tmp/m127b/cylinder_water_samples.json -o /tmp/s7/ship2/cylinder_water.yaml --plots /tmp/s7/ship2/cylinder_water_plots --json)"
wall_seconds: 1365.190288
note: ""
