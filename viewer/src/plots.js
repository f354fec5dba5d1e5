// The plan's and the validation's series beside the scene (uPlot), each with a line at the
// viewer's current time.
import uPlot from 'uplot';

const DEG = 180 / Math.PI;

function cursorLine(getTime) {
  return {
    hooks: {
      draw: [
        (u) => {
          const t = getTime();
          if (t == null || u.scales.x.min == null) return;
          const x = u.valToPos(t, 'x', true);
          const ctx = u.ctx;
          ctx.save();
          ctx.strokeStyle = '#d33';
          ctx.lineWidth = 1.5 * devicePixelRatio;
          ctx.beginPath();
          ctx.moveTo(x, u.bbox.top);
          ctx.lineTo(x, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.restore();
        },
      ],
    },
  };
}

// Series on different x samples, joined on their union (uPlot wants one x array).
function joined(parts) {
  return uPlot.join(parts.map(([x, y]) => [x, y.map((v) => (v == null || !Number.isFinite(v) ? null : v))]));
}

export function plotSpecs(data) {
  const plan = data.plan, val = data.validation;
  const fill = plan.fill_m3 > 0 ? plan.fill_m3 : val ? val.fill_m3 : 0;
  const specs = [];
  const thetaParts = [[plan.waypoint_times_s, plan.theta_rad.map((v) => v * DEG)]];
  const thetaSeries = [{ label: 'plan θ [°]', stroke: '#3a7bd5' }];
  if (val) {
    thetaParts.push([val.series.times_s, val.series.theta_rad.map((v) => v * DEG)]);
    thetaSeries.push({ label: 'replayed θ [°]', stroke: '#999', dash: [4, 4] });
  }
  specs.push({ id: 'theta', title: 'Tilt θ(t) [°]', parts: thetaParts, series: thetaSeries });

  const volParts = [[plan.volume_times_s, plan.volume_m3.map((v) => v * 1e6)]];
  const volSeries = [{ label: 'predicted [ml]', stroke: '#3a7bd5' }];
  if (val) {
    volParts.push([val.series.times_s, val.series.simulated_in_source.map((v) => v * val.fill_m3 * 1e6)]);
    volSeries.push({ label: 'simulated [ml]', stroke: '#e07b39' });
  }
  specs.push({ id: 'volume', title: 'Liquid in the cup vol(t) [ml]', parts: volParts, series: volSeries });

  if (plan.v_out_m_s || val) {
    const parts = [], series = [];
    if (plan.v_out_m_s) {
      parts.push([plan.waypoint_times_s, plan.v_out_m_s]);
      series.push({ label: 'predicted v_out [m/s]', stroke: '#3a7bd5' });
    }
    if (val) {
      parts.push([val.series.times_s, val.series.v_out_m_s.map((v) => (v > 0 ? v : null))]);
      series.push({ label: 'simulated [m/s]', stroke: '#e07b39', points: { show: true, size: 3 } });
    }
    specs.push({ id: 'v_out', title: 'Outflow speed v_out(t) [m/s]', parts, series });
  }
  const it = plan.iterations;
  if (it && it.merit.length > 0) {
    const x = it.merit.map((_, i) => i + 1);
    specs.push({
      id: 'cost',
      title: 'SQP cost per iteration',
      parts: [[x, it.merit], [x, it.cost]],
      series: [{ label: 'merit', stroke: '#6b4fbb' }, { label: 'cost', stroke: '#2e9d5b' }],
      xLabel: 'iteration',
      noCursor: true,
    });
  }
  return { specs, fill };
}

export function buildPlots(container, data, getTime) {
  const { specs } = plotSpecs(data);
  const plots = {};
  for (const spec of specs) {
    const box = document.createElement('div');
    box.className = 'plot';
    box.dataset.plot = spec.id;
    const h = document.createElement('h2');
    h.textContent = spec.title;
    box.appendChild(h);
    container.appendChild(box);
    const aligned = joined(spec.parts);
    const opts = {
      width: Math.max(380, Math.min(640, box.clientWidth - 12 || 420)),
      height: 200,
      scales: { x: { time: false } },
      axes: [{ label: spec.xLabel ?? 't [s]' }, {}],
      series: [{ label: spec.xLabel ?? 't [s]' }, ...spec.series.map((s) => ({ spanGaps: true, width: 1.5, ...s }))],
      plugins: spec.noCursor ? [] : [cursorLine(getTime)],
    };
    const u = new uPlot(opts, aligned, box);
    plots[spec.id] = { uplot: u, data: aligned, parts: spec.parts, labels: spec.series.map((s) => s.label) };
  }
  return plots;
}
