# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 1
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 10
runs_requested: 10
held_out_runs: 2
seed: 1
samples: 1845
outflow_samples: 1013
use: discharge   # the form the planner uses: paper | discharge
forms:
  paper:
    coefficients: {a: 0.3303363298, b: 1.312596728, c: -1.103729397, d: 0.8063296327, e: -1.751563843, f: 1.972289236}
    discharge: 1
    discharge_tilt: 0
    training:
      samples: 685
      r2: 0.8934858703
      v_out_rmse_m_s: 0.05571602871
      v_out_relative_rmse: 0.08889289472
    held_out:
      samples: 328
      r2: -0.3554593326
      v_out_rmse_m_s: 0.05406145082
      v_out_relative_rmse: 0.1195770957
      max_volume_error: 0.07612776296
      mean_volume_error: 0.07561661329
  discharge:
    coefficients: {a: 0.3303363298, b: 1.312596728, c: -1.103729397, d: 0.8063296327, e: -1.751563843, f: 1.972289236}
    discharge: 0.5370996993
    discharge_tilt: -0.03408980593
    training:
      samples: 685
      r2: 0.8934858703
      v_out_rmse_m_s: 0.05571602871
      v_out_relative_rmse: 0.08889289472
    held_out:
      samples: 328
      r2: -0.3554593326
      v_out_rmse_m_s: 0.05406145082
      v_out_relative_rmse: 0.1195770957
      max_volume_error: 0.06707808163
      mean_volume_error: 0.05666272785
command: "pourplan identify oval --liquid viscous --runs 10 --jobs 2 --json --samples /tmp/models/oval_viscous_samples.json --plots /tmp/models/oval_viscous_plots -o data/models/oval_viscous.yaml"
wall_seconds: 215.4089236
note: "made from 10 pours, fewer than the paper's and the default 127"
