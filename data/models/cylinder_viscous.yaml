# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 1
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 10
runs_requested: 10
held_out_runs: 2
seed: 1
samples: 1845
outflow_samples: 1004
use: discharge   # the form the planner uses: paper | discharge
forms:
  paper:
    coefficients: {a: -0.3465933131, b: 3.112038656, c: -2.148288735, d: 1.451384455, e: -3.823984364, f: 4.17405542}
    discharge: 1
    discharge_tilt: 0
    training:
      samples: 681
      r2: 0.876675835
      v_out_rmse_m_s: 0.08202676993
      v_out_relative_rmse: 0.1097159174
    held_out:
      samples: 323
      r2: -0.4240998191
      v_out_rmse_m_s: 0.09298074447
      v_out_relative_rmse: 0.1786976867
      max_volume_error: 0.1630004385
      mean_volume_error: 0.1445999116
  discharge:
    coefficients: {a: -0.3465933131, b: 3.112038656, c: -2.148288735, d: 1.451384455, e: -3.823984364, f: 4.17405542}
    discharge: 0.3707602688
    discharge_tilt: -0.08110427019
    training:
      samples: 681
      r2: 0.876675835
      v_out_rmse_m_s: 0.08202676993
      v_out_relative_rmse: 0.1097159174
    held_out:
      samples: 323
      r2: -0.4240998191
      v_out_rmse_m_s: 0.09298074447
      v_out_relative_rmse: 0.1786976867
      max_volume_error: 0.1198774819
      mean_volume_error: 0.1061099025
command: "pourplan identify cylinder --liquid viscous --runs 10 --jobs 2 --json --samples /tmp/models/cylinder_viscous_samples.json --plots /tmp/models/cylinder_viscous_plots -o data/models/cylinder_viscous.yaml"
wall_seconds: 172.5131059
note: "made from 10 pours, fewer than the paper's and the default 127"
