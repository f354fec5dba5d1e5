# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 4
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 22704
outflow_samples: 13665
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.1861808015, b: 1.772473838, c: -1.445234162, d: 0.607347929, e: -1.122666294, f: 0.9924458996}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10708
      r2: 0.820306203
      v_out_rmse_m_s: 0.04377522401
      v_out_relative_rmse: 0.08167403108
    held_out:
      samples: 2957
      r2: 0.8115256808
      v_out_rmse_m_s: 0.04458191274
      v_out_relative_rmse: 0.0845509856
      max_volume_error: 0.2415383462
      mean_volume_error: 0.1512033099
    cross_validation: {folds: 4, max_volume_error: 0.3206060089, mean_volume_error: 0.1673174585}
  discharge:
    coefficients: {a: 0.1861808015, b: 1.772473838, c: -1.445234162, d: 0.607347929, e: -1.122666294, f: 0.9924458996}
    discharge: 0.6165552144
    discharge_tilt: -0.3150199723
    lag_seconds: 0
    training:
      samples: 10708
      r2: 0.820306203
      v_out_rmse_m_s: 0.04377522401
      v_out_relative_rmse: 0.08167403108
    held_out:
      samples: 2957
      r2: 0.8115256808
      v_out_rmse_m_s: 0.04458191274
      v_out_relative_rmse: 0.0845509856
      max_volume_error: 0.05218493753
      mean_volume_error: 0.0246684598
    cross_validation: {folds: 4, max_volume_error: 0.05836902156, mean_volume_error: 0.02794749756}
  lagged:
    coefficients: {a: 0.5684982621, b: 0.7823146687, c: -0.7124001422, d: 0.6308995137, e: -3.393591436, f: 2.097771574, sw: 0.7911787817, sw2: 2.566748147, s2w: -1.190372665}
    discharge: 0.6892224305
    discharge_tilt: -0.500456672
    discharge_lead: 0.7034996722
    spin_head: 1
    slosh_frequency: 15.72273496
    slosh_damping: 0.4752037718
    lag_seconds: 0
    training:
      samples: 10708
      r2: 0.8802711809
      v_out_rmse_m_s: 0.03573231746
      v_out_relative_rmse: 0.06666790343
    held_out:
      samples: 2957
      r2: 0.8741524229
      v_out_rmse_m_s: 0.03642965306
      v_out_relative_rmse: 0.06908997129
      max_volume_error: 0.0358427766
      mean_volume_error: 0.01884664707
    cross_validation: {folds: 4, max_volume_error: 0.06711443321, mean_volume_error: 0.0218580737}
command: "pourplan identify oval --liquid viscous --runs 127 --dx 0.005 --jobs 2 --samples /tmp/vo127/oval_viscous_samples.json -o /tmp/vo127/oval_viscous.yaml --plots /tmp/vo127/plots --json (shards merged by: pourplan identify merge /tmp/vo127/oval_viscous_samples.json -o /tmp/s7/ship2/oval_viscous.yaml --plots /tmp/s7/ship2/oval_viscous_plots --json)"
wall_seconds: 3124.163119
note: ""
