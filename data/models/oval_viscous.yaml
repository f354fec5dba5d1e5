# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 6
container: {name: "oval", hash: "2ae7e61def2db88e"}
liquid: {name: "viscous", density: 1000, viscosity: 0.01}
dx_m: 0.005
runs: 127
runs_requested: 127
held_out_runs: 25
seed: 1
samples: 31607
outflow_samples: 12432
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 1.178796995, b: -0.9392011209, c: 0.3858105006, d: 0.5899541071, e: -1.034978029, f: 1.063183165}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 9862
      r2: 0.8129564792
      v_out_rmse_m_s: 0.0489906357
      v_out_relative_rmse: 0.08922462092
    held_out:
      samples: 2570
      r2: 0.8669120717
      v_out_rmse_m_s: 0.04847502034
      v_out_relative_rmse: 0.08664631003
      max_volume_error: 0.4777097864
      mean_volume_error: 0.1755323176
    cross_validation: {folds: 4, max_volume_error: 0.5587209044, mean_volume_error: 0.1936865295}
    stop_test: {pours: 20, max_volume_error: 0.3813642995, max_final_volume_error: 0.03783071813, mean_final_volume_error: 0.0186339868}
  discharge:
    coefficients: {a: 1.178796995, b: -0.9392011209, c: 0.3858105006, d: 0.5899541071, e: -1.034978029, f: 1.063183165}
    discharge: 0.6495154335
    discharge_tilt: -0.3665644516
    lag_seconds: 0
    training:
      samples: 9862
      r2: 0.8129564792
      v_out_rmse_m_s: 0.0489906357
      v_out_relative_rmse: 0.08922462092
    held_out:
      samples: 2570
      r2: 0.8669120717
      v_out_rmse_m_s: 0.04847502034
      v_out_relative_rmse: 0.08664631003
      max_volume_error: 0.2343296829
      mean_volume_error: 0.05750488874
    cross_validation: {folds: 4, max_volume_error: 0.3207911339, mean_volume_error: 0.0652189886}
    stop_test: {pours: 20, max_volume_error: 0.2120734626, max_final_volume_error: 0.04411878107, mean_final_volume_error: 0.0170799051}
  lagged:
    coefficients: {a: 1.473382239, b: -1.840102488, c: 1.140597549, d: 0.03796056422, e: -2.415373095, f: 2.02765626, sw: 2.293680217, sw2: 1.174110809, s2w: -1.959108632}
    discharge: 0.7404264332
    discharge_tilt: -1.827440952
    discharge_lead: -1.178112723
    discharge_head: 0.07853318208
    discharge_head_tilt: 1.750859778
    discharge_tilt2: 0.5676777519
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.05271924921
    training:
      samples: 9862
      r2: 0.8916974568
      v_out_rmse_m_s: 0.03727872653
      v_out_relative_rmse: 0.06789420458
    held_out:
      samples: 2570
      r2: 0.9244698218
      v_out_rmse_m_s: 0.03651816297
      v_out_relative_rmse: 0.06527411538
      max_volume_error: 0.06726021756
      mean_volume_error: 0.02743632126
    cross_validation: {folds: 4, max_volume_error: 0.3171192864, mean_volume_error: 0.034784245}
    stop_test: {pours: 20, max_volume_error: 0.1488648089, max_final_volume_error: 0.03371483834, mean_final_volume_error: 0.008807350627}
command: "pourplan identify oval --liquid viscous --runs 127 --jobs 2 --json --samples /work/s31/models/oval_viscous_samples.json -o /work/s31/models/oval_viscous.yaml"
wall_seconds: 732.5148533
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 6.7 %, second-order 7.6 %)"
