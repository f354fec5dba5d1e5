# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31437
outflow_samples: 12055
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.9097045137, b: -0.05482661893, c: -0.175027039, d: 1.160749357, e: -2.883434974, f: 3.092365696}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 9520
      r2: 0.8298385388
      v_out_rmse_m_s: 0.0649296133
      v_out_relative_rmse: 0.1019511467
    held_out:
      samples: 2535
      r2: 0.8661854726
      v_out_rmse_m_s: 0.06778574481
      v_out_relative_rmse: 0.1033465573
      max_volume_error: 0.8262240796
      mean_volume_error: 0.2950369477
    cross_validation: {folds: 4, max_volume_error: 0.9271068504, mean_volume_error: 0.31149613}
    stop_test: {pours: 20, max_volume_error: 0.7467556215, max_final_volume_error: 0.06294308351, mean_final_volume_error: 0.02118423441}
  discharge:
    coefficients: {a: 0.9097045137, b: -0.05482661893, c: -0.175027039, d: 1.160749357, e: -2.883434974, f: 3.092365696}
    discharge: 0.4912888039
    discharge_tilt: -0.4982630609
    lag_seconds: 0
    training:
      samples: 9520
      r2: 0.8298385388
      v_out_rmse_m_s: 0.0649296133
      v_out_relative_rmse: 0.1019511467
    held_out:
      samples: 2535
      r2: 0.8661854726
      v_out_rmse_m_s: 0.06778574481
      v_out_relative_rmse: 0.1033465573
      max_volume_error: 0.371777179
      mean_volume_error: 0.08961888749
    cross_validation: {folds: 4, max_volume_error: 0.554022069, mean_volume_error: 0.09388349929}
    stop_test: {pours: 20, max_volume_error: 0.3621205615, max_final_volume_error: 0.05568957442, mean_final_volume_error: 0.02380464041}
  lagged:
    coefficients: {a: 1.016554943, b: -0.2668053035, c: 0.06776486978, d: -0.2126594112, e: -2.541109625, f: 4.574519616, sw: 2.638877915, sw2: -1.281805808, s2w: -1.041597996}
    discharge: 0.6019807663
    discharge_tilt: -4.094967955
    discharge_lead: -0.5976613895
    discharge_head: 0.08254172015
    discharge_head_tilt: 2.991178634
    discharge_tilt2: 3.041140882
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.07243210904
    training:
      samples: 9520
      r2: 0.8912025388
      v_out_rmse_m_s: 0.05191843512
      v_out_relative_rmse: 0.08152126163
    held_out:
      samples: 2535
      r2: 0.9230827827
      v_out_rmse_m_s: 0.05139235532
      v_out_relative_rmse: 0.07835309636
      max_volume_error: 0.09998067727
      mean_volume_error: 0.03618866999
    cross_validation: {folds: 4, max_volume_error: 0.3128946517, mean_volume_error: 0.04320560203}
    stop_test: {pours: 20, max_volume_error: 0.1199247292, max_final_volume_error: 0.02229324628, mean_final_volume_error: 0.008390278519}
command: "pourplan identify cylinder --liquid viscous --runs 127 --jobs 2 --json --samples /work/s31/models/cylinder_viscous_samples.json -o /work/s31/models/cylinder_viscous.yaml"
wall_seconds: 590.8995928
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 10 %, second-order 11 %)"
