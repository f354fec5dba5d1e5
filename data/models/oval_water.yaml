# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 1
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 10
runs_requested: 10
held_out_runs: 2
seed: 1
samples: 1845
outflow_samples: 1027
use: discharge   # the form the planner uses: paper | discharge
forms:
  paper:
    coefficients: {a: 0.1022841272, b: 1.847851893, c: -1.379739037, d: 0.4544496318, e: -0.4406943587, f: 0.6524543789}
    discharge: 1
    discharge_tilt: 0
    training:
      samples: 705
      r2: 0.8154278675
      v_out_rmse_m_s: 0.07245519883
      v_out_relative_rmse: 0.1144923621
    held_out:
      samples: 322
      r2: -0.8363682407
      v_out_rmse_m_s: 0.06789410314
      v_out_relative_rmse: 0.150379975
      max_volume_error: 0.09480887115
      mean_volume_error: 0.09478799647
  discharge:
    coefficients: {a: 0.1022841272, b: 1.847851893, c: -1.379739037, d: 0.4544496318, e: -0.4406943587, f: 0.6524543789}
    discharge: 0.609247296
    discharge_tilt: -0.48225097
    training:
      samples: 705
      r2: 0.8154278675
      v_out_rmse_m_s: 0.07245519883
      v_out_relative_rmse: 0.1144923621
    held_out:
      samples: 322
      r2: -0.8363682407
      v_out_rmse_m_s: 0.06789410314
      v_out_relative_rmse: 0.150379975
      max_volume_error: 0.06646006557
      mean_volume_error: 0.06257131208
command: "pourplan identify oval --liquid water --runs 10 --jobs 2 --samples /tmp/models/oval_water_samples.json --plots /tmp/models/oval_plots -o data/models/oval_water.yaml"
wall_seconds: 235.2743342
note: "made from 10 pours, fewer than the paper's and the default 127"
