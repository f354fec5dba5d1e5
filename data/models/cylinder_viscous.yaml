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
outflow_samples: 12693
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.5929223484, b: 0.6497309924, c: -0.5423086872, d: 1.362047592, e: -3.79344951, f: 3.744433232}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10099
      r2: 0.759992079
      v_out_rmse_m_s: 0.0810960229
      v_out_relative_rmse: 0.1282934905
    held_out:
      samples: 2594
      r2: 0.8188761195
      v_out_rmse_m_s: 0.08208123405
      v_out_relative_rmse: 0.1255177689
      max_volume_error: 0.8274205961
      mean_volume_error: 0.2903270309
    cross_validation: {folds: 4, max_volume_error: 0.913671178, mean_volume_error: 0.3058730837}
    stop_test: {pours: 20, max_volume_error: 0.7546569803, max_final_volume_error: 0.04622556348, mean_final_volume_error: 0.01604737416}
  discharge:
    coefficients: {a: 0.5929223484, b: 0.6497309924, c: -0.5423086872, d: 1.362047592, e: -3.79344951, f: 3.744433232}
    discharge: 0.4997255929
    discharge_tilt: -0.5138836128
    lag_seconds: 0
    training:
      samples: 10099
      r2: 0.759992079
      v_out_rmse_m_s: 0.0810960229
      v_out_relative_rmse: 0.1282934905
    held_out:
      samples: 2594
      r2: 0.8188761195
      v_out_rmse_m_s: 0.08208123405
      v_out_relative_rmse: 0.1255177689
      max_volume_error: 0.3835401275
      mean_volume_error: 0.09448638452
    cross_validation: {folds: 4, max_volume_error: 0.5517883999, mean_volume_error: 0.09828063047}
    stop_test: {pours: 20, max_volume_error: 0.3756635067, max_final_volume_error: 0.07176361967, mean_final_volume_error: 0.02992352275}
  lagged:
    coefficients: {a: 0.6981292788, b: 0.6971224158, c: -0.6259297125, d: 0.04803113868, e: -5.92259595, f: 7.953053356, sw: 1.956771335, sw2: -0.4504365559, s2w: 0.2813356412}
    discharge: 0.6597976952
    discharge_tilt: -4.999477773
    discharge_lead: -0.5600239216
    discharge_head: 0.03501931458
    discharge_head_tilt: 3.918866126
    discharge_tilt2: 3.703439687
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.07890049853
    training:
      samples: 10099
      r2: 0.847163514
      v_out_rmse_m_s: 0.06471430488
      v_out_relative_rmse: 0.102377697
    held_out:
      samples: 2594
      r2: 0.893874807
      v_out_rmse_m_s: 0.06282974059
      v_out_relative_rmse: 0.09607858545
      max_volume_error: 0.09584730075
      mean_volume_error: 0.03875700675
    cross_validation: {folds: 4, max_volume_error: 0.3341374778, mean_volume_error: 0.04497703427}
    stop_test: {pours: 20, max_volume_error: 0.1142320996, max_final_volume_error: 0.02239483296, mean_final_volume_error: 0.01011372431}
command: "pourplan identify cylinder --liquid viscous --runs 127 --jobs 2 --samples /work/s25/cv/samples.json --json -o /work/s25/cv/model.yaml"
wall_seconds: 937.3313675
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 9.6 %, second-order 12.4 %)"
