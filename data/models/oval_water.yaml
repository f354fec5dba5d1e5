# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31607
outflow_samples: 12832
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 1.00247715, b: -0.4522833904, c: 0.07552043784, d: 0.5316771645, e: -0.8625706248, f: 0.8249232827}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10218
      r2: 0.7638886402
      v_out_rmse_m_s: 0.05712395429
      v_out_relative_rmse: 0.1050825559
    held_out:
      samples: 2614
      r2: 0.8330819716
      v_out_rmse_m_s: 0.05496144713
      v_out_relative_rmse: 0.09960272947
      max_volume_error: 0.4930983474
      mean_volume_error: 0.1722178946
    cross_validation: {folds: 4, max_volume_error: 0.5719147456, mean_volume_error: 0.1921132285}
    stop_test: {pours: 20, max_volume_error: 0.3927151013, max_final_volume_error: 0.05239524493, mean_final_volume_error: 0.01228316595}
  discharge:
    coefficients: {a: 1.00247715, b: -0.4522833904, c: 0.07552043784, d: 0.5316771645, e: -0.8625706248, f: 0.8249232827}
    discharge: 0.6738869964
    discharge_tilt: -0.4635542063
    lag_seconds: 0
    training:
      samples: 10218
      r2: 0.7638886402
      v_out_rmse_m_s: 0.05712395429
      v_out_relative_rmse: 0.1050825559
    held_out:
      samples: 2614
      r2: 0.8330819716
      v_out_rmse_m_s: 0.05496144713
      v_out_relative_rmse: 0.09960272947
      max_volume_error: 0.2441181531
      mean_volume_error: 0.06287093432
    cross_validation: {folds: 4, max_volume_error: 0.3313400917, mean_volume_error: 0.06483739782}
    stop_test: {pours: 20, max_volume_error: 0.2195551534, max_final_volume_error: 0.06227669736, mean_final_volume_error: 0.02488510236}
  lagged:
    coefficients: {a: 1.277155087, b: -1.213926321, c: 0.6639522553, d: 0.1223531289, e: -2.816275555, f: 2.099001806, sw: 2.000869652, sw2: 1.608959749, s2w: -1.722254947}
    discharge: 0.9300020575
    discharge_tilt: -2.816951715
    discharge_lead: -0.9167148829
    discharge_head: -0.200875665
    discharge_head_tilt: 2.658066909
    discharge_tilt2: 1.204813498
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.04908428819
    training:
      samples: 10218
      r2: 0.8488331254
      v_out_rmse_m_s: 0.04570757061
      v_out_relative_rmse: 0.08408151017
    held_out:
      samples: 2614
      r2: 0.89370974
      v_out_rmse_m_s: 0.04385844913
      v_out_relative_rmse: 0.07948155429
      max_volume_error: 0.08516166943
      mean_volume_error: 0.03085199551
    cross_validation: {folds: 4, max_volume_error: 0.321920366, mean_volume_error: 0.03580496137}
    stop_test: {pours: 20, max_volume_error: 0.1529472106, max_final_volume_error: 0.0356042787, mean_final_volume_error: 0.01194532515}
command: "pourplan identify oval --liquid water --runs 127 --jobs 2 --samples /work/s25/ow/samples.json --json -o /work/s25/ow/model.yaml"
wall_seconds: 1108.04098
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 8.5 %, second-order 9.2 %)"
