# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 5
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
    coefficients: {a: -0.2885307164, b: 3.25453143, c: -2.347610925, d: 2.613887853, e: -8.805650066, f: 8.386118715, sw: -3.344698982, sw2: 2.709536812, s2w: 2.90292425}
    discharge: 0.3453480458
    discharge_tilt: -3.635821094
    discharge_lead: -1.723671951
    discharge_head: 0.4524707144
    discharge_head_tilt: 2.615541321
    discharge_tilt2: 2.768089784
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.05713423737
    training:
      samples: 10520
      r2: 0.8573326102
      v_out_rmse_m_s: 0.0541848241
      v_out_relative_rmse: 0.08731408269
    held_out:
      samples: 2850
      r2: 0.8663329464
      v_out_rmse_m_s: 0.05206083693
      v_out_relative_rmse: 0.08510144374
      max_volume_error: 0.03829629314
      mean_volume_error: 0.01805913918
    cross_validation: {folds: 4, max_volume_error: 0.05836654843, mean_volume_error: 0.0202912713}
command: "pourplan identify cylinder --liquid water --runs 127 --dx 0.005 --jobs 2 --samples /tmp/m127b/cylinder_water_samples.json -o /tmp/m127b/cylinder_water.yaml --plots /tmp/m127b/cylinder_water_plots --json (shards merged by: pourplan identify merge /tmp/m127b/cylinder_water_samples.json -o /tmp/s8/ship/cylinder_water.yaml --plots /tmp/s8/ship/cylinder_water_plots --json)"
wall_seconds: 1369.829253
note: ""
