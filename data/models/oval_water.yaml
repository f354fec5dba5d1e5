# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 5
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 22704
outflow_samples: 13713
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.2133193389, b: 1.734237988, c: -1.4381456, d: 0.5749647279, e: -1.014178887, f: 0.8973592869}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10771
      r2: 0.8195117206
      v_out_rmse_m_s: 0.0438114005
      v_out_relative_rmse: 0.08186203884
    held_out:
      samples: 2942
      r2: 0.8128371042
      v_out_rmse_m_s: 0.04426620646
      v_out_relative_rmse: 0.08403938954
      max_volume_error: 0.241618349
      mean_volume_error: 0.1506630198
    cross_validation: {folds: 4, max_volume_error: 0.3152797609, mean_volume_error: 0.1659986447}
  discharge:
    coefficients: {a: 0.2133193389, b: 1.734237988, c: -1.4381456, d: 0.5749647279, e: -1.014178887, f: 0.8973592869}
    discharge: 0.6252986819
    discharge_tilt: -0.3372301001
    lag_seconds: 0
    training:
      samples: 10771
      r2: 0.8195117206
      v_out_rmse_m_s: 0.0438114005
      v_out_relative_rmse: 0.08186203884
    held_out:
      samples: 2942
      r2: 0.8128371042
      v_out_rmse_m_s: 0.04426620646
      v_out_relative_rmse: 0.08403938954
      max_volume_error: 0.05249291556
      mean_volume_error: 0.02469301982
    cross_validation: {folds: 4, max_volume_error: 0.05862512726, mean_volume_error: 0.028327057}
  lagged:
    coefficients: {a: 0.5393123651, b: 0.8253488934, c: -0.7707737919, d: 0.5965557463, e: -3.232512221, f: 1.944850281, sw: 1.10461838, sw2: 2.251067958, s2w: -1.448996385}
    discharge: 0.6218069921
    discharge_tilt: -2.456865604
    discharge_lead: -3.478347731
    discharge_head: 0.2436299443
    discharge_head_tilt: 2.082194333
    discharge_tilt2: 1.46166965
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.03267009788
    training:
      samples: 10771
      r2: 0.8636649305
      v_out_rmse_m_s: 0.03807732457
      v_out_relative_rmse: 0.07114786076
    held_out:
      samples: 2942
      r2: 0.8564599614
      v_out_rmse_m_s: 0.03876581838
      v_out_relative_rmse: 0.07359690319
      max_volume_error: 0.03567365879
      mean_volume_error: 0.01764754811
    cross_validation: {folds: 4, max_volume_error: 0.06491520528, mean_volume_error: 0.01926322075}
command: "pourplan identify oval --liquid water --runs 127 --dx 0.005 --jobs 2 --samples /tmp/m127b/oval_water_samples.json -o /tmp/m127b/oval_water.yaml --plots /tmp/m127b/oval_water_plots --json (shards merged by: pourplan identify merge /tmp/m127b/oval_water_samples.json -o /tmp/s8/ship/oval_water.yaml --plots /tmp/s8/ship/oval_water_plots --json)"
wall_seconds: 1507.491208
note: ""
