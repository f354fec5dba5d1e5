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
    coefficients: {a: 0.5708358686, b: 1.168746729, c: -0.9959875245, d: -1.576502168, e: -3.685060373, f: 7.566238213, sw: 4.725174599, sw2: -2.840993863, s2w: -0.7860775102}
    discharge: 0.557779166
    discharge_tilt: -3.165084105
    discharge_lead: 0.5223026901
    discharge_head: 0.04012845322
    discharge_head_tilt: 2.070705878
    discharge_tilt2: 2.167165771
    spin_head: 1
    slosh_frequency: 10.01345188
    slosh_damping: 0.4980736658
    lag_seconds: 0
    training:
      samples: 10147
      r2: 0.815984896
      v_out_rmse_m_s: 0.07064793222
      v_out_relative_rmse: 0.1117990818
    held_out:
      samples: 2620
      r2: 0.7450469806
      v_out_rmse_m_s: 0.09747851031
      v_out_relative_rmse: 0.1490773052
      max_volume_error: 0.129313419
      mean_volume_error: 0.04422135725
    cross_validation: {folds: 4, max_volume_error: 0.2157435995, mean_volume_error: 0.04015907729}
    stop_test: {pours: 20, max_volume_error: 0.09975122529, max_final_volume_error: 0.03148929303, mean_final_volume_error: 0.01326387409}
command: "pourplan identify cylinder --liquid water --runs 127 --jobs 2 --samples /tmp/s13/cylinder_water.samples.json -o /tmp/s13/cylinder_water.yaml (shards merged by: pourplan identify merge cylinder_water.v2.samples.json -o cylinder_water.v2.yaml --plots plots_cyl)"
wall_seconds: 1843.074639
note: "pours 79 rerun with another particle jitter after their simulation blew up"
