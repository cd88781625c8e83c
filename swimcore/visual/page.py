"""The explorer's HTML: one file, no network.  Plotly's JavaScript is inlined (plotly's
``get_plotlyjs``), the atlas's data is a JSON script element, and the page's own script
(APP) draws the map, fills the hover text and, on a click, the orbit panel."""

import html as _html
import json

STYLE = """
body { font-family: sans-serif; margin: 12px; color: #222; }
h1 { font-size: 18px; margin: 0 0 4px 0; }
#subtitle { font-size: 13px; color: #555; margin: 0 0 8px 0; }
#controls { font-size: 14px; margin-bottom: 6px; }
#controls label { margin-right: 18px; }
#main { display: flex; gap: 10px; flex-wrap: wrap; }
#map { width: 700px; height: 580px; }
#side { width: 620px; }
#orbit-title { font-size: 14px; min-height: 40px; white-space: pre-line; }
#angles { width: 620px; height: 260px; }
#shapes { width: 620px; height: 280px; }
#errors { color: #b00; font-size: 13px; white-space: pre-line; }
"""

APP = r"""
(function () {
  "use strict";
  window.explorerErrors = window.explorerErrors || [];
  const D = JSON.parse(document.getElementById("atlas-data").textContent);
  const gSel = document.getElementById("gamma");
  const qSel = document.getElementById("quantity");
  const title = document.getElementById("orbit-title");
  D.gammas.forEach(function (g, i) { gSel.add(new Option("\u03b3 = " + g, String(i))); });
  gSel.disabled = D.gammas.length < 2;
  const QUANTITIES = [
    ["regime", "which orbits are stable"],
    ["forward log_rho", "forward orbit: ln \u03c1"],
    ["backward log_rho", "backward orbit: ln \u03c1"],
    ["forward V", "forward orbit: V"],
    ["backward V", "backward orbit: V"],
  ];
  QUANTITIES.forEach(function (q) { qSel.add(new Option(q[1], q[0])); });
  const COLOUR = {forward: "#c0392b", backward: "#1f5fa8"};
  const DASH = ["solid", "dash", "dot", "dashdot", "longdash", "longdashdot", "solid", "dash"];
  let selected = null;

  function fmt(v) { return v === null || v === undefined ? "none" : Number(v).toPrecision(5); }
  function rho(lr) { return lr === null || lr === undefined ? null : Math.exp(lr); }
  function verdict(s, b, i, j) {
    if (!s[b].converged[i][j]) return "not converged";
    return s[b].stable[i][j] ? "stable" : "unstable";
  }
  function hover(s) {
    return D.beta.map(function (b, i) {
      return D.omega.map(function (w, j) {
        return [fmt(b), fmt(w),
          fmt(s.forward.V[i][j]), fmt(rho(s.forward.log_rho[i][j])), verdict(s, "forward", i, j),
          fmt(s.backward.V[i][j]), fmt(rho(s.backward.log_rho[i][j])), verdict(s, "backward", i, j),
          D.regimes[s.regime[i][j]]];
      });
    });
  }
  function steps(colours) {
    const n = colours.length, out = [];
    colours.forEach(function (c, k) { out.push([k / n, c]); out.push([(k + 1) / n, c]); });
    return out;
  }
  function mapTraces() {
    const gi = Number(gSel.value), s = D.slices[gi], q = qSel.value;
    const heat = {
      type: "heatmap", x: D.omega, y: D.beta, customdata: hover(s), name: "atlas",
      hovertemplate: "\u03b2 = %{customdata[0]}, \u03c9 = %{customdata[1]}<br>" +
        "forward: V = %{customdata[2]}, \u03c1 = %{customdata[3]} (%{customdata[4]})<br>" +
        "backward: V = %{customdata[5]}, \u03c1 = %{customdata[6]} (%{customdata[7]})<br>" +
        "%{customdata[8]}<extra></extra>",
    };
    if (q === "regime") {
      Object.assign(heat, {
        z: s.regime, colorscale: steps(D.colours), zmin: -0.5, zmax: D.colours.length - 0.5,
        colorbar: {tickvals: D.regimes.map(function (_, k) { return k; }), ticktext: D.regimes,
          thickness: 14, tickfont: {size: 11}},
      });
    } else {
      const parts = q.split(" "), z = s[parts[0]][parts[1]];
      const label = parts[1] === "V" ? "V" : "ln \u03c1<br>(colour<br>within \u00b13)";
      Object.assign(heat, {z: z, colorbar: {title: {text: label}, thickness: 14}});
      if (parts[1] === "log_rho") {
        // Plotly's RdBu runs from blue (low) to red: stable blue, unstable red; the colour
        // saturates beyond |ln rho| = 3 (up to ~150 where an orbit is far from stable)
        Object.assign(heat, {colorscale: "RdBu", zmin: -3, zmax: 3});
      } else {
        heat.colorscale = "Viridis";
      }
    }
    const sx = [], sy = [];
    D.orbit_beta_index.forEach(function (i) {
      D.orbit_omega_index.forEach(function (j) { sx.push(D.omega[j]); sy.push(D.beta[i]); });
    });
    const traces = [heat, {
      type: "scatter", mode: "markers", x: sx, y: sy, hoverinfo: "skip", name: "orbits computed",
      marker: {size: 3, color: "rgba(0,0,0,0.45)"}, showlegend: false,
    }];
    if (selected && selected.gi === gi) {
      traces.push({type: "scatter", mode: "markers", x: [D.omega[selected.jo]],
        y: [D.beta[selected.ib]], hoverinfo: "skip", showlegend: false,
        marker: {size: 14, symbol: "square-open", color: "black", line: {width: 2}}});
    }
    return traces;
  }
  // the axes end at the outer cells' edges: no padding around the map, which the
  // background (the colour of a cell without a value) would show as a frame of such cells
  function edges(v, log) {
    const u = log ? v.map(Math.log10) : v, n = u.length;
    const h0 = n > 1 ? (u[1] - u[0]) / 2 : 0.5, h1 = n > 1 ? (u[n - 1] - u[n - 2]) / 2 : 0.5;
    return [u[0] - h0, u[n - 1] + h1];
  }
  function drawMap() {
    const layout = {
      title: {text: D.title + "<br>\u03b3 = " + D.gammas[Number(gSel.value)], font: {size: 13}},
      xaxis: {title: {text: "\u03c9"}, type: D.log_omega ? "log" : "linear",
        range: edges(D.omega, D.log_omega)},
      yaxis: {title: {text: "\u03b2"}, range: edges(D.beta, false)},
      margin: {l: 60, r: 20, t: 60, b: 50},
      plot_bgcolor: "#bdbdbd", hovermode: "closest",
    };
    return Plotly.react("map", mapTraces(), layout, {displaylogo: false, responsive: true});
  }
  function nearest(list, k) {
    let best = 0;
    list.forEach(function (v, n) { if (Math.abs(v - k) < Math.abs(list[best] - k)) best = n; });
    return best;
  }
  function showOrbits(gi, ib, jo) {
    const kb = nearest(D.orbit_beta_index, ib), ko = nearest(D.orbit_omega_index, jo);
    const pb = D.orbit_beta_index[kb], po = D.orbit_omega_index[ko];
    const s = D.slices[gi], cell = s.orbits[kb][ko];
    selected = {gi: gi, ib: pb, jo: po};
    let text = "orbits at \u03b2 = " + fmt(D.beta[pb]) + ", \u03c9 = " + fmt(D.omega[po]) +
      ", \u03b3 = " + D.gammas[gi];
    if (pb !== ib || po !== jo) {
      text += "\n(the precomputed point nearest the cell clicked, \u03b2 = " + fmt(D.beta[ib]) +
        ", \u03c9 = " + fmt(D.omega[jo]) + ")";
    }
    ["forward", "backward"].forEach(function (b) {
      text += "\n" + b + ": " + verdict(s, b, pb, po) + ", V = " + fmt(s[b].V[pb][po]) +
        ", \u03c1 = " + fmt(rho(s[b].log_rho[pb][po]));
    });
    title.textContent = text;
    title.dataset.beta = String(D.beta[pb]);
    title.dataset.omega = String(D.omega[po]);
    const angles = [], shapes = [], notes = [];
    const reach = D.lengths.reduce(function (a, c) { return a + c; }, 0);
    ["forward", "backward"].forEach(function (b, row) {
      const o = cell[b];
      if (!o) {
        notes.push({x: 0, y: -row * 1.6 * reach, xref: "x", yref: "y", showarrow: false,
          text: b + ": no orbit", xanchor: "left"});
        return;
      }
      o.z.forEach(function (series, k) {
        angles.push({type: "scatter", mode: "lines", x: o.t, y: series,
          name: b + " " + D.state_names[k],
          line: {color: COLOUR[b], dash: DASH[k % DASH.length], width: 2}});
      });
      o.shapes.forEach(function (pts, k) {
        const x0 = pts[0][0], y0 = pts[0][1];
        const dx = k * (reach + 0.8), dy = -row * 1.6 * reach;
        shapes.push({type: "scatter", mode: "lines+markers", showlegend: false, hoverinfo: "skip",
          x: pts.map(function (p) { return p[0] - x0 + dx; }),
          y: pts.map(function (p) { return p[1] - y0 + dy; }),
          line: {color: COLOUR[b], width: 5}, marker: {size: 6, color: "white",
          line: {color: "black", width: 1}}});
        shapes.push({type: "scatter", mode: "markers", showlegend: false, hoverinfo: "skip",
          x: [dx], y: [dy], marker: {size: 9, color: "black", symbol: "triangle-up"}});
        if (row === 0) {
          notes.push({x: dx, y: 0.9 * reach, xref: "x", yref: "y", showarrow: false,
            text: "t/T = " + o.phases[k]});
        }
      });
      notes.push({x: -0.9 * reach, y: -row * 1.6 * reach, xref: "x", yref: "y",
        showarrow: false, text: b, textangle: -90});
    });
    Plotly.react("angles", angles, {
      title: {text: "one period: \u03b8(t) and the joint angles", font: {size: 13}},
      xaxis: {title: {text: "t / T"}}, yaxis: {title: {text: "radians"}},
      margin: {l: 55, r: 10, t: 35, b: 40}, legend: {font: {size: 10}},
    }, {displayModeBar: false, responsive: true});
    Plotly.react("shapes", shapes, {
      title: {text: "the shape at phases of the period (head's tip marked)", font: {size: 13}},
      xaxis: {visible: false}, yaxis: {visible: false, scaleanchor: "x"},
      annotations: notes, margin: {l: 10, r: 10, t: 35, b: 10},
    }, {displayModeBar: false, responsive: true});
    drawMap();
  }
  function onClick(ev) {
    const p = ev.points.find(function (q) { return q.data.type === "heatmap"; }) || ev.points[0];
    const gi = Number(gSel.value);
    let ib = D.beta.indexOf(p.y), jo = D.omega.indexOf(p.x);
    if (Array.isArray(p.pointIndex)) { ib = p.pointIndex[0]; jo = p.pointIndex[1]; }
    if (ib < 0 || jo < 0) return;
    showOrbits(gi, ib, jo);
  }
  gSel.addEventListener("change", function () {
    if (selected) showOrbits(Number(gSel.value), selected.ib, selected.jo); else drawMap();
  });
  qSel.addEventListener("change", drawMap);
  drawMap().then(function () {
    document.getElementById("map").on("plotly_click", onClick);
    document.body.dataset.ready = "yes";
  });
})();
"""


def html(data):
    """The page of ``data`` (explorer.page_data) as one HTML document."""
    from plotly.offline import get_plotlyjs

    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    title = _html.escape(f"{data['model']} swimmer: {data['title']}")
    subtitle = _html.escape(
        f"model {data['model']} ({data['n_links']} links); {len(data['beta'])} x "
        f"{len(data['omega'])} (beta, omega) points at {len(data['gammas'])} gamma; the "
        f"orbits of {len(data['orbit_beta_index'])} x {len(data['orbit_omega_index'])} of "
        "them (the small dots) computed ahead: hover a cell for its numbers, click one for "
        "its orbits"
    )
    return (
        "<!DOCTYPE html>\n<html lang='en'>\n<head>\n<meta charset='utf-8'>\n"
        f"<title>{title}</title>\n<style>{STYLE}</style>\n"
        "<script>window.explorerErrors = [];\n"
        "window.addEventListener('error', function (e) { window.explorerErrors.push("
        "String(e.message)); var el = document.getElementById('errors'); "
        "if (el) el.textContent += e.message + '\\n'; });\n"
        "window.addEventListener('unhandledrejection', function (e) { "
        "window.explorerErrors.push('unhandled rejection: ' + String(e.reason)); });</script>\n"
        f"<script>{get_plotlyjs()}</script>\n</head>\n<body>\n"
        f"<h1>{title}</h1>\n<p id='subtitle'>{subtitle}</p>\n"
        "<div id='controls'><label>&gamma; <select id='gamma'></select></label>"
        "<label>shown <select id='quantity'></select></label></div>\n"
        "<div id='errors'></div>\n"
        "<div id='main'><div id='map'></div><div id='side'>"
        "<div id='orbit-title'>Click a cell of the map for its orbits.</div>"
        "<div id='angles'></div><div id='shapes'></div></div></div>\n"
        f"<script type='application/json' id='atlas-data'>{payload}</script>\n"
        f"<script>{APP}</script>\n</body>\n</html>\n"
    )
