// replay.html's script (cgtc-plot, src/replay/replay.js): inlined into the page. It reads the
// JSON block #replay-data, draws the world as SVG and moves every body to the slider's time.
// World frame: x east, y north (m); headings clockwise from north (deg). Text goes in with
// textContent only.
(function () {
  "use strict";
  var SVG_NS = "http://www.w3.org/2000/svg";
  var W = 960, H = 720, MARGIN = 24;
  var data = JSON.parse(document.getElementById("replay-data").textContent);

  function el(name, attrs, parent) {
    var e = document.createElementNS(SVG_NS, name);
    for (var k in attrs) { if (Object.prototype.hasOwnProperty.call(attrs, k)) { e.setAttribute(k, attrs[k]); } }
    if (parent) { parent.appendChild(e); }
    return e;
  }
  function text(parent, x, y, s, color) {
    var t = el("text", { x: x, y: y, fill: color || "#333", "class": "label" }, parent);
    t.textContent = s;
    return t;
  }

  // The extent of everything drawn, one scale on both axes.
  var xs = [], ys = [];
  data.discs.forEach(function (d) {
    var r = Math.max(d.r, d.ring);
    xs.push(d.x - r, d.x + r); ys.push(d.y - r, d.y + r);
  });
  data.bodies.forEach(function (b) {
    for (var i = 0; i < b.t.length; i++) { xs.push(b.x[i]); ys.push(b.y[i]); }
  });
  data.paths.forEach(function (p) {
    for (var i = 0; i + 1 < p.xy.length; i += 2) { xs.push(p.xy[i]); ys.push(p.xy[i + 1]); }
  });
  // Land does not widen the view (a coastline may run far beyond the route); it is drawn
  // where the view holds it.
  if (xs.length === 0) { xs.push(-100, 100); ys.push(-100, 100); }
  var x0 = Math.min.apply(null, xs), x1 = Math.max.apply(null, xs);
  var y0 = Math.min.apply(null, ys), y1 = Math.max.apply(null, ys);
  var pad = 0.05 * Math.max(x1 - x0, y1 - y0, 200);
  x0 -= pad; x1 += pad; y0 -= pad; y1 += pad;
  var s = Math.min((W - 2 * MARGIN) / (x1 - x0), (H - 2 * MARGIN) / (y1 - y0));
  var tx = MARGIN + ((W - 2 * MARGIN) - s * (x1 - x0)) / 2 - s * x0;
  var ty = MARGIN + ((H - 2 * MARGIN) - s * (y1 - y0)) / 2 + s * y1;
  function px(x) { return s * x + tx; }
  function py(y) { return -s * y + ty; }

  var svg = el("svg", { width: W, height: H, viewBox: "0 0 " + W + " " + H, id: "replay-svg" });
  document.getElementById("stage").appendChild(svg);
  // Metres to pixels: x east to the right, y north up.
  var world = el("g", { id: "world", transform: "matrix(" + [s, 0, 0, -s, tx, ty].join(" ") + ")" }, svg);
  var overlay = el("g", { id: "overlay" }, svg);
  var thin = { "vector-effect": "non-scaling-stroke" };
  function withThin(a) { for (var k in thin) { a[k] = thin[k]; } return a; }

  // A scale bar of a round length, bottom left.
  (function () {
    var target = (W - 2 * MARGIN) / 5 / s, mag = Math.pow(10, Math.floor(Math.log10(target)));
    var len = [1, 2, 5, 10].map(function (f) { return f * mag; }).filter(function (l) { return l <= target; }).pop() || mag;
    var bx = MARGIN, by = H - 10;
    el("line", { x1: bx, y1: by, x2: bx + len * s, y2: by, stroke: "#333", "stroke-width": 2 }, overlay);
    text(overlay, bx, by - 4, (len >= 1000 ? len / 1000 + " km" : len + " m"));
    text(overlay, W - MARGIN - 10, MARGIN, "N ↑");
  })();

  // Land, filled by the even-odd rule (a hole is water).
  data.shapes.forEach(function (sh, k) {
    var d = "";
    sh.rings.forEach(function (ring) {
      for (var i = 0; i + 1 < ring.length; i += 2) { d += (i === 0 ? "M" : "L") + ring[i] + "," + ring[i + 1] + " "; }
      d += "Z ";
    });
    el("path", withThin({ d: d, "fill-rule": "evenodd", fill: "#d9cba3", stroke: "#7a6a4f", "class": "land", id: "land-" + k }), world);
  });
  // Obstacles (with their clearance rings) and the destination.
  data.discs.forEach(function (d) {
    if (d.goal) {
      el("circle", withThin({ cx: d.x, cy: d.y, r: d.r, fill: "none", stroke: "#2ca02c", "stroke-width": 1.5 }), world);
    } else {
      el("circle", withThin({ cx: d.x, cy: d.y, r: d.r, fill: "#999", "fill-opacity": 0.5, stroke: "#555" }), world);
      if (d.ring > d.r) {
        el("circle", withThin({ cx: d.x, cy: d.y, r: d.ring, fill: "none", stroke: "#999", "stroke-dasharray": "5 4" }), world);
      }
    }
  });
  if (data.discs.length <= 30) {
    data.discs.forEach(function (d) { text(overlay, px(d.x) + 3, py(d.y) - 3, d.name, d.goal ? "#2ca02c" : "#333"); });
  }

  // Every body's whole track, faint; the plans, dashed, each shown while in force.
  data.bodies.forEach(function (b) {
    var pts = [];
    for (var i = 0; i < b.t.length; i++) { pts.push(b.x[i] + "," + b.y[i]); }
    el("polyline", withThin({ points: pts.join(" "), fill: "none", stroke: b.color, "stroke-opacity": 0.25, "stroke-width": 1 }), world);
  });
  var pathEls = data.paths.map(function (p, k) {
    var pts = [];
    for (var i = 0; i + 1 < p.xy.length; i += 2) { pts.push(p.xy[i] + "," + p.xy[i + 1]); }
    return el("polyline", withThin({ points: pts.join(" "), fill: "none", stroke: "#1f77b4", "stroke-width": 1.2, "stroke-dasharray": "6 4", "class": "plan", id: "plan-" + k }), world);
  });
  var markEls = data.marks.map(function (m) {
    return el("circle", { cx: px(m[1]), cy: py(m[2]), r: 2.5, fill: "#fff", stroke: "#000", "class": "mark" }, overlay);
  });
  var eventRings = data.events.map(function (e) {
    if (!e.at) { return null; }
    var color = e.kind === "emergency" || /violation/.test(e.kind) ? "#d62728" : e.kind === "replan" ? "#ff7f0e" : "#9467bd";
    return el("circle", { cx: px(e.at[0]), cy: py(e.at[1]), r: 5, fill: "none", stroke: color, "stroke-width": 1.5, "class": "event-ring" }, overlay);
  });

  // The dynamic part: trails as sailed, same-instant lines, domains, markers, names.
  var own = data.bodies.findIndex(function (b) { return b.own; });
  var dyn = data.bodies.map(function (b, j) {
    var o = {};
    o.trail = el("polyline", withThin({ fill: "none", stroke: b.color, "stroke-width": b.own ? 2.2 : 1.5 }), world);
    o.link = j === own ? null : el("line", withThin({ stroke: "#888", "stroke-dasharray": "3 3" }), world);
    o.domain = b.domain > 0 ? el("circle", withThin({ r: b.domain, fill: b.color, "fill-opacity": 0.06, stroke: b.color, "stroke-dasharray": "4 3" }), world) : null;
    o.marker = el("g", { id: "body-" + j, "class": b.own ? "body own" : "body" }, overlay);
    var k = b.own ? 1.3 : 1;
    el("polygon", { points: [0, -10 * k, 6 * k, 7 * k, 0, 3 * k, -6 * k, 7 * k].join(" "), fill: b.color, stroke: "#000", "stroke-width": 0.6, "class": "hull" }, o.marker);
    el("circle", { cx: 0, cy: 0, r: 1.5, fill: "#fff", "class": "centre" }, o.marker);
    o.name = text(overlay, 0, 0, b.name, b.color);
    return o;
  });

  // A body's state at time t: linear between samples (heading along the shorter arc); null
  // before its first sample or after its last.
  function stateAt(b, t) {
    var n = b.t.length;
    if (n === 0 || t < b.t[0] - 1e-9 || t > b.t[n - 1] + 1e-9) { return null; }
    var lo = 0, hi = n - 1;
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (b.t[mid] <= t) { lo = mid; } else { hi = mid; } }
    var i = lo, k = Math.min(i + 1, n - 1);
    var f = b.t[k] > b.t[i] ? Math.min(Math.max((t - b.t[i]) / (b.t[k] - b.t[i]), 0), 1) : 0;
    var dh = ((b.h[k] - b.h[i]) % 360 + 540) % 360 - 180;
    return {
      i: i, f: f,
      x: b.x[i] + (b.x[k] - b.x[i]) * f,
      y: b.y[i] + (b.y[k] - b.y[i]) * f,
      h: ((b.h[i] + dh * f) % 360 + 360) % 360,
      rudder: b.rudder[i]
    };
  }

  var slider = document.getElementById("time");
  var endT = data.end_t_s > 0 ? data.end_t_s : 0;
  slider.max = String(endT);
  document.getElementById("title").textContent = data.title;
  document.getElementById("subtitle").textContent = data.subtitle;
  var readout = document.getElementById("readout");
  var eventList = document.getElementById("events");
  var eventItems = data.events.map(function (e) {
    var li = document.createElement("li");
    li.className = "future " + e.kind;
    li.textContent = e.t.toFixed(0) + " s — " + e.text;
    li.addEventListener("click", function () { setTime(e.t); });
    eventList.appendChild(li);
    return li;
  });

  function fmt(v, d) {
    if (v === null || v === undefined) { return "—"; }
    var s = v.toFixed(d);
    return /^-0(\.0*)?$/.test(s) ? s.slice(1) : s;
  }

  var current = 0;
  function setTime(t) {
    t = Math.min(Math.max(Number(t) || 0, 0), endT);
    current = t;
    if (String(slider.value) !== String(t)) { slider.value = String(t); }
    document.getElementById("clock").textContent = "t = " + t.toFixed(1) + " s";
    var states = data.bodies.map(function (b) { return stateAt(b, t); });
    var me = own >= 0 ? states[own] : null;
    data.bodies.forEach(function (b, j) {
      var st = states[j], o = dyn[j];
      var pts = [];
      var upto = st ? st.i : (b.t.length && t > b.t[b.t.length - 1] ? b.t.length - 1 : -1);
      for (var i = 0; i <= upto; i++) { pts.push(b.x[i] + "," + b.y[i]); }
      if (st) { pts.push(st.x + "," + st.y); }
      o.trail.setAttribute("points", pts.join(" "));
      var vis = st ? "visible" : "hidden";
      o.marker.setAttribute("visibility", vis);
      o.name.setAttribute("visibility", vis);
      if (o.domain) { o.domain.setAttribute("visibility", vis); }
      if (o.link) { o.link.setAttribute("visibility", st && me ? "visible" : "hidden"); }
      if (!st) { return; }
      o.marker.setAttribute("transform", "translate(" + px(st.x) + " " + py(st.y) + ") rotate(" + st.h + ")");
      o.marker.setAttribute("data-x", st.x);
      o.marker.setAttribute("data-y", st.y);
      o.name.setAttribute("x", px(st.x) + 10);
      o.name.setAttribute("y", py(st.y) - 8);
      if (o.domain) { o.domain.setAttribute("cx", st.x); o.domain.setAttribute("cy", st.y); }
      if (o.link && me) {
        o.link.setAttribute("x1", me.x); o.link.setAttribute("y1", me.y);
        o.link.setAttribute("x2", st.x); o.link.setAttribute("y2", st.y);
      }
    });
    data.paths.forEach(function (p, k) {
      pathEls[k].setAttribute("visibility", t >= p.from - 1e-9 && t < p.until + 1e-9 ? "visible" : "hidden");
    });
    data.marks.forEach(function (m, k) { markEls[k].setAttribute("fill", t >= m[0] - 1e-9 ? "#000" : "#fff"); });
    var latest = -1;
    data.events.forEach(function (e, k) {
      var past = t >= e.t - 1e-9;
      if (past) { latest = k; }
      if (eventRings[k]) { eventRings[k].setAttribute("visibility", past ? "visible" : "hidden"); }
    });
    eventItems.forEach(function (li, k) {
      var past = k <= latest;
      li.classList.toggle("future", !past);
      li.classList.toggle("now", k === latest);
    });
    // The readout: every body's position and heading, the own ship's rudder, every other
    // body's distance from the own ship (red inside the two domains' sum).
    while (readout.firstChild) { readout.removeChild(readout.firstChild); }
    var head = document.createElement("tr");
    ["", "east m", "north m", "hdg °", "dist m"].forEach(function (h) {
      var th = document.createElement("th"); th.textContent = h; head.appendChild(th);
    });
    readout.appendChild(head);
    data.bodies.forEach(function (b, j) {
      var st = states[j], tr = document.createElement("tr");
      var dist = null;
      if (st && me && j !== own) {
        dist = Math.hypot(st.x - me.x, st.y - me.y);
        if (dist < b.domain + data.bodies[own].domain) { tr.className = "inside"; }
      }
      var cells = [b.name, st && fmt(st.x, 0), st && fmt(st.y, 0), st && fmt(st.h, 1),
        j === own ? (st ? "δ " + fmt(st.rudder, 1) + "°" : "—") : fmt(dist, 0)];
      cells.forEach(function (c) { var td = document.createElement("td"); td.textContent = c || "—"; tr.appendChild(td); });
      readout.appendChild(tr);
    });
  }

  slider.addEventListener("input", function () { stop(); setTime(slider.value); });
  var playing = false, last = null;
  var button = document.getElementById("play");
  function stop() { playing = false; button.textContent = "Play"; }
  function frame(now) {
    if (!playing) { return; }
    if (last !== null) {
      var speed = Number(document.getElementById("speed").value) || 30;
      var t = current + (now - last) / 1000 * speed;
      setTime(t);
      if (t >= endT) { stop(); return; }
    }
    last = now;
    window.requestAnimationFrame(frame);
  }
  button.addEventListener("click", function () {
    if (playing) { stop(); return; }
    if (current >= endT) { setTime(0); }
    playing = true; last = null; button.textContent = "Pause";
    window.requestAnimationFrame(frame);
  });
  var m = /[#&]t=([0-9.]+)/.exec(window.location.hash);
  setTime(m ? m[1] : 0);
  // For scripts and tests: the data, the time, and the metres-to-pixels map of the drawing.
  window.cgtcReplay = {
    data: data,
    setTime: setTime,
    time: function () { return current; },
    toPixel: function (x, y) { return [px(x), py(y)]; }
  };
})();
