# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31437
outflow_samples: 12058
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.941480643, b: -0.1165190126, c: -0.1471866351, d: 1.182569701, e: -2.929730843, f: 3.164761422}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 9537
      r2: 0.8303858677
      v_out_rmse_m_s: 0.0654496667
      v_out_relative_rmse: 0.1024415662
    held_out:
      samples: 2521
      r2: 0.8668776323
      v_out_rmse_m_s: 0.06816899502
      v_out_relative_rmse: 0.1036563542
      max_volume_error: 0.8238991309
      mean_volume_error: 0.2933519381
    cross_validation: {folds: 4, max_volume_error: 0.9248678481, mean_volume_error: 0.3100164061}
    stop_test: {pours: 20, max_volume_error: 0.7461235458, max_final_volume_error: 0.06037417869, mean_final_volume_error: 0.02026470033}
  discharge:
    coefficients: {a: 0.941480643, b: -0.1165190126, c: -0.1471866351, d: 1.182569701, e: -2.929730843, f: 3.164761422}
    discharge: 0.4944618022
    discharge_tilt: -0.5047622164
    lag_seconds: 0
    training:
      samples: 9537
      r2: 0.8303858677
      v_out_rmse_m_s: 0.0654496667
      v_out_relative_rmse: 0.1024415662
    held_out:
      samples: 2521
      r2: 0.8668776323
      v_out_rmse_m_s: 0.06816899502
      v_out_relative_rmse: 0.1036563542
      max_volume_error: 0.371690672
      mean_volume_error: 0.08925660227
    cross_validation: {folds: 4, max_volume_error: 0.5496422439, mean_volume_error: 0.09391316902}
    stop_test: {pours: 20, max_volume_error: 0.3641071758, max_final_volume_error: 0.05684406426, mean_final_volume_error: 0.02425524519}
  lagged:
    coefficients: {a: 1.061566712, b: -0.3872703126, c: 0.1500469068, d: -0.2804941009, e: -2.551163246, f: 4.6422926, sw: 2.985282391, sw2: -1.306279336, s2w: -1.346255372}
    discharge: 0.6187602276
    discharge_tilt: -4.070021847
    discharge_lead: -0.5972978048
    discharge_head: 0.06216944894
    discharge_head_tilt: 2.981899833
    discharge_tilt2: 2.986722723
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.07179890753
    training:
      samples: 9537
      r2: 0.8898911505
      v_out_rmse_m_s: 0.0527336138
      v_out_relative_rmse: 0.08253844915
    held_out:
      samples: 2521
      r2: 0.9226013695
      v_out_rmse_m_s: 0.05197901114
      v_out_relative_rmse: 0.07903820188
      max_volume_error: 0.100559095
      mean_volume_error: 0.03564843058
    cross_validation: {folds: 4, max_volume_error: 0.318249798, mean_volume_error: 0.04317524175}
    stop_test: {pours: 20, max_volume_error: 0.1223458714, max_final_volume_error: 0.02132181932, mean_final_volume_error: 0.008468081808}
command: "pourplan identify cylinder --liquid water --runs 127 --jobs 2 --json --samples /work/s31/models/cylinder_water_samples.json -o /work/s31/models/cylinder_water.yaml"
wall_seconds: 634.9867992
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 10.1 %, second-order 11.1 %)"
