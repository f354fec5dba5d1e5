# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 4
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
    coefficients: {a: 0.5940265563, b: 0.7353891103, c: -0.7059439864, d: 0.4946875575, e: -3.302170446, f: 2.047397342, sw: 1.237882454, sw2: 2.457602045, s2w: -1.535646281}
    discharge: 0.7053933196
    discharge_tilt: -0.5003779788
    discharge_lead: 0.4070798899
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.05362231968
    training:
      samples: 10771
      r2: 0.8756852954
      v_out_rmse_m_s: 0.03636000089
      v_out_relative_rmse: 0.06793902434
    held_out:
      samples: 2942
      r2: 0.8696260269
      v_out_rmse_m_s: 0.03694518772
      v_out_relative_rmse: 0.07014043603
      max_volume_error: 0.04431616895
      mean_volume_error: 0.02061452057
    cross_validation: {folds: 4, max_volume_error: 0.07263438775, mean_volume_error: 0.02313007633}
command: "pourplan identify oval --liquid water --runs 127 --dx 0.005 --jobs 2 --samples /tmp/m127b/oval_water_samples.json -o /tmp/m127b/oval_water.yaml --plots /tmp/m127b/oval_water_plots --json (shards merged by: pourplan identify merge /tmp/m127b/oval_water_samples.json -o /tmp/s7/ship2/oval_water.yaml --plots /tmp/s7/ship2/oval_water_plots --json)"
wall_seconds: 1498.175897
note: ""
