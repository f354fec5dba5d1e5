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
outflow_samples: 12767
use: lagged   # the form the planner uses: paper | discharge | lagged
forms:
  paper:
    coefficients: {a: 0.5681939192, b: 0.6665388938, c: -0.5278554398, d: 1.358831258, e: -3.994472773, f: 4.058676957}
    discharge: 1
    discharge_tilt: 0
    lag_seconds: 0
    training:
      samples: 10147
      r2: 0.7388275524
      v_out_rmse_m_s: 0.08416594403
      v_out_relative_rmse: 0.1331910923
    held_out:
      samples: 2620
      r2: 0.802102299
      v_out_rmse_m_s: 0.08588141242
      v_out_relative_rmse: 0.1313414566
      max_volume_error: 0.8314904484
      mean_volume_error: 0.2935556871
    cross_validation: {folds: 4, max_volume_error: 0.9137545654, mean_volume_error: 0.3094018671}
    stop_test: {pours: 20, max_volume_error: 0.7579891688, max_final_volume_error: 0.04641127854, mean_final_volume_error: 0.02072076067}
  discharge:
    coefficients: {a: 0.5681939192, b: 0.6665388938, c: -0.5278554398, d: 1.358831258, e: -3.994472773, f: 4.058676957}
    discharge: 0.4892661352
    discharge_tilt: -0.4909806969
    lag_seconds: 0
    training:
      samples: 10147
      r2: 0.7388275524
      v_out_rmse_m_s: 0.08416594403
      v_out_relative_rmse: 0.1331910923
    held_out:
      samples: 2620
      r2: 0.802102299
      v_out_rmse_m_s: 0.08588141242
      v_out_relative_rmse: 0.1313414566
      max_volume_error: 0.3826823024
      mean_volume_error: 0.09279738447
    cross_validation: {folds: 4, max_volume_error: 0.5383849729, mean_volume_error: 0.09851822293}
    stop_test: {pours: 20, max_volume_error: 0.3752039151, max_final_volume_error: 0.07308501803, mean_final_volume_error: 0.02993686483}
  lagged:
    coefficients: {a: 0.6502245716, b: 0.7896794794, c: -0.6685949785, d: -0.2582753147, e: -5.872576223, f: 8.412287849, sw: 2.399898655, sw2: -0.7736861436, s2w: 0.1858938804}
    discharge: 0.5656985862
    discharge_tilt: -4.847601088
    discharge_lead: -0.6750968052
    discharge_head: 0.1691867316
    discharge_head_tilt: 3.79844676
    discharge_tilt2: 3.549170709
    spin_head: 1
    slosh_frequency: 0
    slosh_damping: 0
    lag_seconds: 0.07996010555
    training:
      samples: 10147
      r2: 0.8280876758
      v_out_rmse_m_s: 0.06828514333
      v_out_relative_rmse: 0.1080600109
    held_out:
      samples: 2620
      r2: 0.8800511992
      v_out_rmse_m_s: 0.06686159905
      v_out_relative_rmse: 0.1022537889
      max_volume_error: 0.08827376217
      mean_volume_error: 0.03768174356
    cross_validation: {folds: 4, max_volume_error: 0.3366310394, mean_volume_error: 0.04592302098}
    stop_test: {pours: 20, max_volume_error: 0.1057165992, max_final_volume_error: 0.02227621615, mean_final_volume_error: 0.01125259919}
command: "pourplan identify cylinder --liquid water --runs 127 --jobs 2 --samples /work/s17/cw/samples.json --json -o /work/s17/cw/model.yaml (shards merged by: pourplan identify merge samples.json -o model_ho.yaml --json)"
wall_seconds: 1146.532657
note: "lagged form: the first-order lag, chosen by the held-out pours' largest volume error (first-order 8.8 %, second-order 12.9 %); pours 79 rerun with another particle jitter after their simulation blew up"
