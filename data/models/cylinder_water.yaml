# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model
version: 1
container: {name: "cylinder", hash: "fa2564389b154dc3"}
liquid: {name: "water", density: 1000, viscosity: 0.001}
dx_m: 0.005
runs: 10
runs_requested: 10
held_out_runs: 2
seed: 1
samples: 1845
outflow_samples: 1029
use: discharge   # the form the planner uses: paper | discharge
forms:
  paper:
    coefficients: {a: -0.1627812499, b: 2.662963773, c: -1.87924618, d: 1.356339355, e: -3.60365352, f: 4.046791463}
    discharge: 1
    discharge_tilt: 0
    training:
      samples: 706
      r2: 0.859944553
      v_out_rmse_m_s: 0.09036710523
      v_out_relative_rmse: 0.1197250456
    held_out:
      samples: 323
      r2: -0.717901702
      v_out_rmse_m_s: 0.09658607735
      v_out_relative_rmse: 0.1850314347
      max_volume_error: 0.1680570601
      mean_volume_error: 0.1474947106
  discharge:
    coefficients: {a: -0.1627812499, b: 2.662963773, c: -1.87924618, d: 1.356339355, e: -3.60365352, f: 4.046791463}
    discharge: 0.3560887004
    discharge_tilt: -0.1753184728
    training:
      samples: 706
      r2: 0.859944553
      v_out_rmse_m_s: 0.09036710523
      v_out_relative_rmse: 0.1197250456
    held_out:
      samples: 323
      r2: -0.717901702
      v_out_rmse_m_s: 0.09658607735
      v_out_relative_rmse: 0.1850314347
      max_volume_error: 0.1156906575
      mean_volume_error: 0.09796603859
command: "pourplan identify cylinder --runs 10 --dx 0.005 --jobs 2 --plots id2/plots --samples id2/samples.json -o id2/model.yaml (shards merged by: pourplan identify merge /tmp/scratch/id2/samples.json -o data/models/cylinder_water.yaml --plots /tmp/models/cylinder_plots)"
wall_seconds: 181.5090956
note: "made from 10 pours, fewer than the paper's and the default 127"
