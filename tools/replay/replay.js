// The replay page's script (tools/replay/replay.js, embedded by tools/replay_page.cpp).
//
// It reads the run from the JSON in #replay-data and only looks things up by tick: positions
// are expanded from each robot's path changes, links come as tick intervals, every mission
// term comes with the tick at which the monitor (in C++) decided it. Nothing here evaluates a
// formula or a link; that would be a second semantics to keep in step with core/.
//
// The state at the current tick is mirrored into the DOM for tests: <output id="tick">, the
// counters, <table id="state"> (a row per robot with data-robot, data-row, data-col and a cell
// per term with data-term-status; data-colour, the robot's colour, as `mitl render` draws it),
// <ul id="links">, <ul id="relays"> (the relay events of the tick: data-tick, data-from, data-to,
// data-seq, data-first, data-requests) and on the canvas data-cell (the cell size in CSS px) and
// data-relays-drawn (relay arcs drawn in the frame, the last three ticks'). A trace with online tasks also gets
// the task panel, <ol id="tasks">: a <li class="task"> per task (data-at, data-robot,
// data-taken-at, data-accepted, data-reason, data-status at the tick, data-arriving) with a
// <li class="request"> per request it made (data-request, data-for, data-collected,
// data-delivered, data-answer, data-reason, data-latency, data-state and data-holder at the
// tick); a trace without tasks has none of it. `#t=N` in the URL opens at tick N, paused.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('replay-data').textContent);
  const T = data.ticks;
  const rows = data.map.length;
  const cols = data.map[0].length;
  const robots = data.robots;
  const N = robots.length;
  const tpu = data.ticks_per_unit;
  const EV = {};
  data.event_types.forEach((name, k) => { EV[name] = k; });
  const $ = (id) => document.getElementById(id);

  const clampTick = (t) => Math.max(0, Math.min(T - 1, Math.round(Number.isFinite(t) ? t : 0)));

  // ---- positions: changes per robot, expanded to one cell per tick while that stays small ----
  const chTick = [];
  const chCell = [];
  for (const r of robots) {
    const p = r.path;
    const n = p.length / 3;
    const tk = new Int32Array(n);
    const ce = new Int32Array(n);
    for (let k = 0; k < n; ++k) {
      tk[k] = p[3 * k];
      ce[k] = p[3 * k + 1] * cols + p[3 * k + 2];
    }
    chTick.push(tk);
    chCell.push(ce);
  }
  /** Index of the change in effect at tick t (the last one at or before t). */
  function changeAt(i, t) {
    const tk = chTick[i];
    let lo = 0;
    let hi = tk.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (tk[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  // A table of robots x ticks makes scrubbing a lookup; past 8M entries (32 MB) the binary
  // search over the changes is used instead, which is still only robots x log(moves) a frame.
  let dense = null;
  if (N * T <= (1 << 23)) {
    dense = new Int32Array(N * T);
    for (let i = 0; i < N; ++i) {
      const tk = chTick[i];
      const ce = chCell[i];
      for (let k = 0; k < tk.length; ++k) dense.fill(ce[k], i * T + tk[k], i * T + (k + 1 < tk.length ? tk[k + 1] : T));
    }
  }
  const cellAt = (i, t) => (dense ? dense[i * T + t] : chCell[i][changeAt(i, t)]);
  const dropped = (i, t) => robots[i].drop >= 0 && t >= robots[i].drop;

  // ---- links: [a, b, first, last] per interval, sorted by first tick ----
  const L = data.links;
  function linksAt(t) {
    const out = [];
    for (let k = 0; k < L.length; k += 4) {
      if (L[k + 2] > t) break;
      if (L[k + 3] >= t) out.push(k);
    }
    return out;
  }

  // ---- events and the counters over them ----
  const events = data.events;
  const evTick = Int32Array.from(events, (e) => e[0]);
  /** Number of events at or before tick t. */
  function eventsUpTo(t) {
    let lo = 0;
    let hi = events.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (evTick[mid] <= t) lo = mid + 1; else hi = mid;
    }
    return lo;
  }
  const cumCollected = new Int32Array(events.length + 1);
  const cumDelivered = new Int32Array(events.length + 1);
  const cumLost = new Int32Array(events.length + 1);
  const shown = [];  // events worth a log line: first copies, losses, reports, drops
  events.forEach((e, k) => {
    const type = e[1];
    const first = (type === EV.collect || type === EV.deliver || type === EV.relay || type === EV.ack) ? e[5] === 1 : true;
    cumCollected[k + 1] = cumCollected[k] + (type === EV.collect && first ? 1 : 0);
    cumDelivered[k + 1] = cumDelivered[k] + (type === EV.deliver && first ? 1 : 0);
    cumLost[k + 1] = cumLost[k] + (type === EV.lost ? 1 : 0);
    if (first) shown.push(k);
  });
  const dropTicks = robots.map((r) => r.drop).filter((d) => d >= 0).sort((a, b) => a - b);

  // ---- mission terms ----
  const terms = data.terms;
  const termsOf = robots.map(() => []);
  terms.forEach((term, k) => termsOf[term.robot].push(k));
  const statusAt = (term, t) => (t < term.decided_at ? 'pending' : term.status);
  const STATUS_COLOUR = { pending: '#c98a00', satisfied: '#2a9d3a', violated: '#d62728' };
  const STATUS_FILL = { pending: 'rgba(201,138,0,0.10)', satisfied: 'rgba(42,157,58,0.20)', violated: 'rgba(214,39,40,0.22)' };

  // ---- online tasks (data.tasks only in a trace that has them) ----
  // Every tick below comes from C++ (replay_page.cpp): the task event's, the first collect and
  // deliver carrying each request, the carriers, the recipient's answer, the monitor's
  // decision of each term. Here they are only compared with the current tick.
  const tasks = data.tasks || [];
  const TASK = '#c2185b';
  const TASK_FILL = 'rgba(194,24,91,0.12)';
  const PULSE = Math.max(8, 3 * tpu);  // ticks for which an arrival is marked at its robot
  /** What a task is at tick t: upcoming, then pending until the monitor decides it. */
  function taskStatusAt(task, t) {
    if (t < task.at) return 'upcoming';
    if (t < task.decided_at) return 'pending';
    return task.holds ? 'satisfied' : 'violated';
  }
  /** Where request q of `task` is at tick t: [state, robot], state one of none (not made yet),
   * waiting (with the task's robot, for a collector), carried (by an agile robot), delivered
   * (to its recipient). */
  function requestAt(task, q, t) {
    if (task.taken_at === null || t < task.taken_at) return ['none', -1];
    if (q.collected === null || t < q.collected) return ['waiting', task.robot];
    if (q.delivered === null || t < q.delivered) {
      let holder = -1;
      for (const c of q.carriers) {
        if (c[0] > t) break;
        holder = c[1];
      }
      return ['carried', holder];
    }
    return ['delivered', q.for];
  }

  // ---- colours: each robot's comes from C++ (robot_colour(i, n) in tools/svg_writer.hpp), the
  // one `mitl render` gives it; the palette and hues below only for a page without them ----
  const PALETTE = ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
  const colour = (i) => robots[i].colour ||
    (N <= PALETTE.length ? PALETTE[i] : 'hsl(' + ((i * 137.508) % 360).toFixed(1) + ',65%,42%)');
  const RELAY = '#2a9d8f';
  const hasRelays = events.some((e) => e[1] === EV.relay);
  const regionColour = (k) => (data.regions.length <= PALETTE.length ? PALETTE[(k + 1) % PALETTE.length]
                                                                      : 'hsl(' + ((k * 97.3) % 360).toFixed(1) + ',45%,50%)');

  // ---- canvas layout and the static layer (map, regions, named cells) ----
  const canvas = $('map');
  const ctx = canvas.getContext('2d');
  const staticLayer = document.createElement('canvas');
  let cell = 20;
  let pad = 22;
  let dpr = 1;

  // The cell size fits the map into the room beside the side panel (at least 320 px either
  // way): CELL_MIN px at the least (very large maps), CELL_MAX at the most (small ones).
  const CELL_MIN = 2;
  const CELL_MAX = 64;
  function layout() {
    const availW = Math.max(320, window.innerWidth - 440);
    const availH = Math.max(320, window.innerHeight - 60);
    cell = Math.max(CELL_MIN, Math.min(CELL_MAX, Math.floor(Math.min(availW / cols, availH / rows))));
    pad = 22;
    dpr = window.devicePixelRatio || 1;
    const w = pad + cols * cell + 2;
    const h = pad + rows * cell + 2;
    for (const c of [canvas, staticLayer]) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    canvas.style.width = w + 'px';
    canvas.style.height = h + 'px';
    canvas.dataset.cell = String(cell);
    canvas.dataset.availWidth = String(availW);
    canvas.dataset.availHeight = String(availH);
    drawStatic();
  }

  function drawStatic() {
    const g = staticLayer.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#fff';
    g.fillRect(0, 0, staticLayer.width, staticLayer.height);
    // Row and column numbers every 5 (or more) cells.
    const every = cell >= 14 ? 5 : cell >= 6 ? 16 : 32;
    g.fillStyle = '#666';
    g.font = '10px "DejaVu Sans", sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    for (let c = 0; c < cols; c += every) g.fillText(String(c), pad + (c + 0.5) * cell, pad / 2);
    g.textAlign = 'right';
    for (let r = 0; r < rows; r += every) g.fillText(String(r), pad - 3, pad + (r + 0.5) * cell);
    g.translate(pad, pad);
    data.regions.forEach((reg, k) => {
      const x = reg.cols[0] * cell;
      const y = reg.rows[0] * cell;
      const w = (reg.cols[1] - reg.cols[0] + 1) * cell;
      const h = (reg.rows[1] - reg.rows[0] + 1) * cell;
      g.globalAlpha = 0.07;
      g.fillStyle = regionColour(k);
      g.fillRect(x, y, w, h);
      g.globalAlpha = 1;
    });
    if (cell >= 8) {
      g.strokeStyle = '#e6e6e6';
      g.lineWidth = 1;
      g.beginPath();
      for (let r = 0; r <= rows; ++r) { g.moveTo(0, r * cell + 0.5); g.lineTo(cols * cell, r * cell + 0.5); }
      for (let c = 0; c <= cols; ++c) { g.moveTo(c * cell + 0.5, 0); g.lineTo(c * cell + 0.5, rows * cell); }
      g.stroke();
    }
    g.fillStyle = '#3b3b3b';
    for (let r = 0; r < rows; ++r) {
      const line = data.map[r];
      for (let c = 0; c < cols; ++c) if (line.charCodeAt(c) === 35 /* '#' */) g.fillRect(c * cell, r * cell, cell, cell);
    }
    // Outlines and names over the obstacles; the names as light watermarks under the robots.
    data.regions.forEach((reg, k) => {
      const w = (reg.cols[1] - reg.cols[0] + 1) * cell;
      const h = (reg.rows[1] - reg.rows[0] + 1) * cell;
      // As large as fits: a third of the region's height, the name within 80% of its width.
      g.font = 'bold 100px "DejaVu Sans", sans-serif';
      const size = Math.min(64, 0.35 * h, (0.8 * w * 100) / Math.max(1, g.measureText(reg.name).width));
      if (size >= 8) {
        g.globalAlpha = 0.16;
        g.font = 'bold ' + size.toFixed(0) + 'px "DejaVu Sans", sans-serif';
        g.textAlign = 'center';
        g.textBaseline = 'middle';
        g.fillStyle = '#000';
        g.fillText(reg.name, reg.cols[0] * cell + w / 2, reg.rows[0] * cell + h / 2);
      }
      g.strokeStyle = regionColour(k);
      g.globalAlpha = 0.75;
      g.lineWidth = cell >= 8 ? 2 : 1;
      g.strokeRect(reg.cols[0] * cell + 1, reg.rows[0] * cell + 1, (reg.cols[1] - reg.cols[0] + 1) * cell - 2,
                   (reg.rows[1] - reg.rows[0] + 1) * cell - 2);
      g.globalAlpha = 1;
    });
    if (cell >= 18) {
      g.font = '9px "DejaVu Sans", sans-serif';
      g.textAlign = 'left';
      g.textBaseline = 'bottom';
      g.fillStyle = '#333';
      for (const nc of data.cells) g.fillText(nc.name, nc.cell[1] * cell + 2, (nc.cell[0] + 1) * cell - 1);
    }
  }

  const cx = (idx) => ((idx % cols) + 0.5) * cell;
  const cy = (idx) => (Math.floor(idx / cols) + 0.5) * cell;

  // ---- where each robot is drawn at tick t: robots sharing a cell (a meeting, an agile robot
  // flying over) side by side around its centre, so each stays visible and the messages
  // between them have a length. [x, y, r] per robot, r the marker's radius. ----
  const agileLast = [];
  for (let i = 0; i < N; ++i) if (robots[i].kind !== 'agile') agileLast.push(i);
  for (let i = 0; i < N; ++i) if (robots[i].kind === 'agile') agileLast.push(i);
  function placeAt(t) {
    const sharing = new Map();
    for (const i of agileLast) {
      const c = cellAt(i, t);
      sharing.set(c, (sharing.get(c) || 0) + 1);
    }
    const placed = new Map();
    const out = new Array(N);
    for (const i of agileLast) {
      const c = cellAt(i, t);
      const many = sharing.get(c);
      const slot = placed.get(c) || 0;
      placed.set(c, slot + 1);
      const r0 = Math.max(2, cell * (many > 2 ? 0.2 : many > 1 ? 0.26 : 0.36));
      const off = cell * (many > 2 ? 0.27 : 0.22);
      const angle = Math.PI * (0.75 + (2 * slot) / many);
      out[i] = [cx(c) + (many > 1 ? Math.cos(angle) * off : 0), cy(c) + (many > 1 ? Math.sin(angle) * off : 0), r0, many];
    }
    return out;
  }

  /** A relay: an arc from (x0, y0) to (x1, y1) bulging to its left, with its head at the end,
   * and a badge (a ring with a double arrow) on the midpoint; visible when both ends share a cell. */
  function relayArc(x0, y0, x1, y1, width) {
    let dx = x1 - x0;
    let dy = y1 - y0;
    let len = Math.hypot(dx, dy);
    if (len < 0.5) { dx = 1; dy = 0; len = 1; }
    const ux = dx / len;
    const uy = dy / len;
    const bulge = Math.max(6, cell * 0.35, len * 0.3);
    const mx = (x0 + x1) / 2 + uy * bulge;
    const my = (y0 + y1) / 2 - ux * bulge;
    ctx.strokeStyle = RELAY;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.quadraticCurveTo(mx, my, x1, y1);
    ctx.stroke();
    // The head along the curve's tangent at its end (from the control point).
    let tx = x1 - mx;
    let ty = y1 - my;
    const tl = Math.hypot(tx, ty) || 1;
    tx /= tl;
    ty /= tl;
    arrowHead(x1, y1, tx, ty, Math.max(4, Math.min(9, cell * 0.25)), RELAY);
    const bx = (x0 + x1) / 2 + uy * bulge * 0.5;
    const by = (y0 + y1) / 2 - ux * bulge * 0.5;
    const br = Math.max(5, Math.min(9, cell * 0.2));
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.arc(bx, by, br, 0, 2 * Math.PI);
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.stroke();
    ctx.font = 'bold ' + Math.round(br * 1.3) + 'px "DejaVu Sans", sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillStyle = RELAY;
    ctx.fillText('\u21c4', bx, by + 0.5);
  }

  // ---- state ----
  let tick = 0;
  let playing = false;
  let selected = -1;
  let selectedTask = -1;
  let speed = 10;
  let lastFrame = 0;
  let carry = 0;
  const showLabels = () => $('labels').checked;

  function arrow(x0, y0, x1, y1, colourText, width, dashed, cross) {
    const dx = x1 - x0;
    const dy = y1 - y0;
    const len = Math.hypot(dx, dy);
    if (len < 1) return;
    const ux = dx / len;
    const uy = dy / len;
    const shrink = Math.min(len / 3, cell * 0.42);
    const ax = x0 + ux * shrink;
    const ay = y0 + uy * shrink;
    const bx = x1 - ux * shrink;
    const by = y1 - uy * shrink;
    ctx.strokeStyle = colourText;
    ctx.lineWidth = width;
    ctx.setLineDash(dashed ? [4, 3] : []);
    ctx.beginPath();
    ctx.moveTo(ax, ay);
    ctx.lineTo(bx, by);
    ctx.stroke();
    ctx.setLineDash([]);
    const head = Math.max(4, Math.min(10, cell * 0.3));
    if (cross) {
      const mx = (ax + bx) / 2;
      const my = (ay + by) / 2;
      ctx.beginPath();
      ctx.moveTo(mx - head / 2, my - head / 2); ctx.lineTo(mx + head / 2, my + head / 2);
      ctx.moveTo(mx + head / 2, my - head / 2); ctx.lineTo(mx - head / 2, my + head / 2);
      ctx.stroke();
      return;
    }
    arrowHead(bx, by, ux, uy, head, colourText);
  }

  /** A filled head of `size` px with its tip at (x, y), pointing along the unit vector (ux, uy). */
  function arrowHead(x, y, ux, uy, size, fill) {
    ctx.fillStyle = fill;
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x - ux * size - uy * size * 0.55, y - uy * size + ux * size * 0.55);
    ctx.lineTo(x - ux * size + uy * size * 0.55, y - uy * size - ux * size * 0.55);
    ctx.closePath();
    ctx.fill();
  }

  function draw(t, active) {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(staticLayer, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, pad * dpr, pad * dpr);

    // Term cells, nested when several share a cell.
    const depth = new Map();
    const labelled = [];  // [atom, label, colour]
    /** The box of atom a ([robot, row, col]) of an F or G term; false when too small to draw. */
    function termBox(a, kind, stroke, fill, alpha) {
      const key = a[1] * cols + a[2];
      const d = Math.min(depth.get(key) || 0, 3);
      depth.set(key, d + 1);
      const inset = 1 + d * Math.max(1, cell * 0.09);
      const x = a[2] * cell + inset;
      const y = a[1] * cell + inset;
      const s = cell - 2 * inset;
      if (s <= 0) return false;
      ctx.globalAlpha = alpha;
      ctx.fillStyle = fill;
      ctx.fillRect(x, y, s, s);
      ctx.strokeStyle = stroke;
      ctx.lineWidth = Math.max(1, Math.min(3, cell * 0.09));
      ctx.setLineDash(kind === 'F' ? [Math.max(2, cell * 0.15), Math.max(1, cell * 0.08)] : []);
      ctx.strokeRect(x, y, s, s);
      ctx.setLineDash([]);
      ctx.globalAlpha = 1;
      return true;
    }
    const termLabel = (a, term) => robots[a[0]].name + ' ' + term.term.split(' ')[0];
    for (const term of terms) {
      const st = statusAt(term, t);
      const mine = selected < 0 || term.robot === selected || term.atoms.some((a) => a[0] === selected);
      for (const a of term.atoms) {
        if (!termBox(a, term.kind, STATUS_COLOUR[st], STATUS_FILL[st], mine ? 1 : 0.35)) continue;
        if (mine && cell >= 22 && showLabels()) labelled.push([a, termLabel(a, term), STATUS_COLOUR[st]]);
      }
    }
    // A task's terms from its arrival until the monitor decides each.
    tasks.forEach((task, k) => {
      if (t < task.at) return;
      const mine = selectedTask < 0 || selectedTask === k;
      for (const term of task.terms) {
        if (t >= term.decided_at) continue;
        for (const a of term.atoms) {
          if (!termBox(a, term.kind, TASK, TASK_FILL, mine ? 1 : 0.35)) continue;
          if (mine && cell >= 22 && showLabels()) labelled.push([a, 'task ' + termLabel(a, term), TASK]);
        }
      }
    });

    // Sensing ranges.
    if ($('ranges').checked) {
      for (let i = 0; i < N; ++i) {
        if (dropped(i, t)) continue;
        const c = cellAt(i, t);
        const rad = robots[i].sensing_radius * cell;
        if (!(rad > 0) || rad > 4 * cols * cell) continue;
        ctx.fillStyle = colour(i);
        ctx.strokeStyle = colour(i);
        ctx.globalAlpha = 0.07;
        ctx.beginPath();
        if (data.metric === 'chebyshev') ctx.rect(cx(c) - rad, cy(c) - rad, 2 * rad, 2 * rad);
        else ctx.arc(cx(c), cy(c), rad, 0, 2 * Math.PI);
        ctx.fill();
        ctx.globalAlpha = 0.55;
        ctx.lineWidth = 1;
        ctx.setLineDash([3, 2]);
        ctx.stroke();
        ctx.setLineDash([]);
        ctx.globalAlpha = 1;
      }
    }

    // Trails.
    const mode = $('trails').value;
    if (mode !== 'off') {
      ctx.lineJoin = 'round';
      ctx.lineCap = 'round';
      for (let i = 0; i < N; ++i) {
        const k1 = changeAt(i, t);
        const k0 = mode === 'all' ? 0 : changeAt(i, Math.max(0, t - 20 * robots[i].step_ticks));
        if (k1 === k0) continue;
        const ce = chCell[i];
        ctx.strokeStyle = colour(i);
        ctx.globalAlpha = selected < 0 || selected === i ? 0.6 : 0.2;
        ctx.lineWidth = Math.max(1, cell * (selected === i ? 0.2 : 0.11));
        ctx.setLineDash(robots[i].kind === 'agile' ? [Math.max(3, cell * 0.3), Math.max(2, cell * 0.2)] : []);
        ctx.beginPath();
        ctx.moveTo(cx(ce[k0]), cy(ce[k0]));
        for (let k = k0 + 1; k <= k1; ++k) ctx.lineTo(cx(ce[k]), cy(ce[k]));
        ctx.stroke();
        ctx.setLineDash([]);
      }
      ctx.globalAlpha = 1;
    }

    // Links: dark with a light casing, so they read over any trail colour.
    ctx.beginPath();
    for (const k of active) {
      const a = cellAt(L[k], t);
      const b = cellAt(L[k + 1], t);
      ctx.moveTo(cx(a), cy(a));
      ctx.lineTo(cx(b), cy(b));
    }
    ctx.strokeStyle = 'rgba(255,255,255,0.9)';
    ctx.lineWidth = Math.max(1.5, cell * 0.12) + 3;
    ctx.stroke();
    ctx.strokeStyle = '#1a1a1a';
    ctx.lineWidth = Math.max(1.5, cell * 0.12);
    ctx.stroke();

    // Task requests on their way at t: a dashed line from the robot holding one to the one it
    // is for (every such line while there are few, else those of the selected task).
    const onTheWay = [];  // [holder, state, task index, the robot it is for]
    tasks.forEach((task, k) => {
      for (const q of task.requests) {
        const [state, holder] = requestAt(task, q, t);
        if ((state === 'waiting' || state === 'carried') && holder >= 0) onTheWay.push([holder, state, k, q.for]);
      }
    });
    for (const [holder, state, k, to] of onTheWay) {
      if (state !== 'carried' || to < 0 || (selectedTask >= 0 ? selectedTask !== k : onTheWay.length > 6)) continue;
      const a = cellAt(holder, t);
      const b = cellAt(to, t);
      ctx.globalAlpha = 0.6;
      ctx.strokeStyle = TASK;
      ctx.lineWidth = Math.max(1, cell * 0.06);
      ctx.setLineDash([Math.max(2, cell * 0.2), Math.max(2, cell * 0.2)]);
      ctx.beginPath();
      ctx.moveTo(cx(a), cy(a));
      ctx.lineTo(cx(b), cy(b));
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.globalAlpha = 1;
    }

    // Messages of the last three ticks, fading, between where their robots were drawn at the
    // message's tick (apart when they shared a cell). Relays are arcs with a badge.
    const places = new Map();
    const placeOf = (i, at) => {
      if (!places.has(at)) places.set(at, placeAt(at));
      return places.get(at)[i];
    };
    let relaysDrawn = 0;
    const relaysShown = new Set();  // (from, to, tick): a retry in the same tick draws no second arc
    for (let k = eventsUpTo(t - 3); k < events.length && evTick[k] <= t; ++k) {
      const e = events[k];
      const type = e[1];
      if (type !== EV.collect && type !== EV.deliver && type !== EV.relay && type !== EV.ack && type !== EV.lost) continue;
      if (e[2] < 0 || e[3] < 0) continue;
      const [ax, ay] = placeOf(e[2], e[0]);
      const [bx, by] = placeOf(e[3], e[0]);
      ctx.globalAlpha = 1 - (t - e[0]) / 3.5;
      const w = Math.max(1.5, cell * 0.1);
      if (type === EV.collect) arrow(ax, ay, bx, by, '#ff7f0e', w, false, false);
      else if (type === EV.deliver) arrow(ax, ay, bx, by, '#7b2cbf', w, false, false);
      else if (type === EV.relay) {
        const key = e[2] + ',' + e[3] + ',' + e[0];
        if (!relaysShown.has(key)) {
          relaysShown.add(key);
          relayArc(ax, ay, bx, by, w);
          ++relaysDrawn;
        }
      } else if (type === EV.ack) arrow(ax, ay, bx, by, '#777', Math.max(1, w * 0.5), false, false);
      else arrow(ax, ay, bx, by, '#d62728', w, true, true);
      ctx.globalAlpha = 1;
    }
    canvas.dataset.relaysDrawn = String(relaysDrawn);

    // Robots, the agile ones last (they fly over the others).
    const names = showLabels() && (N <= 40 || cell >= 16);
    if (!places.has(t)) places.set(t, placeAt(t));
    const here = places.get(t);
    for (const i of agileLast) {
      const [x, y, r0] = here[i];
      const gone = dropped(i, t);
      ctx.fillStyle = gone ? '#bbbbbb' : colour(i);
      ctx.strokeStyle = '#000';
      ctx.lineWidth = cell >= 10 ? 1.2 : 0.6;
      ctx.beginPath();
      if (robots[i].kind === 'agile') {
        const s = r0 * 1.25;
        ctx.moveTo(x, y - s); ctx.lineTo(x + s, y); ctx.lineTo(x, y + s); ctx.lineTo(x - s, y); ctx.closePath();
      } else {
        ctx.arc(x, y, r0, 0, 2 * Math.PI);
      }
      ctx.fill();
      ctx.stroke();
      if (gone) {
        ctx.lineWidth = Math.max(1.5, cell * 0.1);
        ctx.beginPath();
        ctx.moveTo(x - r0, y - r0); ctx.lineTo(x + r0, y + r0);
        ctx.moveTo(x + r0, y - r0); ctx.lineTo(x - r0, y + r0);
        ctx.stroke();
      }
      if (i === selected) {
        ctx.strokeStyle = '#000';
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(x, y, r0 + Math.max(3, cell * 0.15), 0, 2 * Math.PI);
        ctx.stroke();
      }
      if ((names && cell >= 14) || i === selected) {
        const size = Math.max(9, Math.min(13, cell * 0.34));
        ctx.font = 'bold ' + size.toFixed(0) + 'px "DejaVu Sans", sans-serif';
        ctx.textAlign = 'center';
        ctx.textBaseline = 'middle';
        const inside = ctx.measureText(robots[i].name).width <= 2 * r0 * 1.1;
        ctx.lineWidth = 3;
        ctx.strokeStyle = inside ? 'rgba(0,0,0,0.35)' : '#fff';
        const ly = inside ? y : y - r0 - size * 0.7;
        ctx.strokeText(robots[i].name, x, ly);
        ctx.fillStyle = inside ? '#fff' : '#000';
        ctx.fillText(robots[i].name, x, ly);
      }
    }

    // A task's arrival: a ring widening from its robot and fading over PULSE ticks.
    tasks.forEach((task, k) => {
      if (t < task.at || t >= task.at + PULSE || task.robot < 0) return;
      const c = cellAt(task.robot, t);
      const phase = (t - task.at) / PULSE;
      ctx.globalAlpha = (selectedTask < 0 || selectedTask === k ? 1 : 0.4) * (1 - 0.8 * phase);
      ctx.strokeStyle = TASK;
      ctx.lineWidth = Math.max(2, cell * 0.12);
      ctx.beginPath();
      ctx.arc(cx(c), cy(c), cell * (0.55 + 1.2 * phase), 0, 2 * Math.PI);
      ctx.stroke();
      if (cell >= 14) {
        ctx.font = 'bold 10px "DejaVu Sans", sans-serif';
        ctx.textAlign = 'center';
        ctx.textBaseline = 'bottom';
        ctx.lineWidth = 3;
        ctx.strokeStyle = '#fff';
        ctx.strokeText('task', cx(c), cy(c) - cell * 0.55);
        ctx.fillStyle = TASK;
        ctx.fillText('task', cx(c), cy(c) - cell * 0.55);
      }
      ctx.globalAlpha = 1;
    });
    // Requests on their way, as envelopes at the robot that has them: open (white) while they
    // wait at their task's robot, filled while an agile robot carries them. Three at most a
    // robot, then "+n".
    const perRobot = new Map();
    for (const [holder, state, k] of onTheWay) {
      const n = perRobot.get(holder) || 0;
      perRobot.set(holder, n + 1);
      const c = cellAt(holder, t);
      const s = Math.max(5, Math.min(12, cell * 0.34));
      const x = cx(c) + cell * 0.2 + Math.min(n, 3) * s * 1.1;
      const y = cy(c) - cell * 0.2 - s;
      ctx.globalAlpha = selectedTask < 0 || selectedTask === k ? 1 : 0.4;
      if (n >= 3) {
        if (n === 3) {
          ctx.font = 'bold 9px "DejaVu Sans", sans-serif';
          ctx.textAlign = 'left';
          ctx.textBaseline = 'top';
          ctx.fillStyle = TASK;
          ctx.fillText('+' + (onTheWay.filter((w) => w[0] === holder).length - 3), x, y);
        }
        ctx.globalAlpha = 1;
        continue;
      }
      ctx.fillStyle = state === 'carried' ? TASK : '#fff';
      ctx.strokeStyle = state === 'carried' ? '#000' : TASK;
      ctx.lineWidth = 1.2;
      ctx.fillRect(x, y, s, s * 0.72);
      ctx.strokeRect(x, y, s, s * 0.72);
      ctx.strokeStyle = state === 'carried' ? '#fff' : TASK;
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.lineTo(x + s / 2, y + s * 0.4);
      ctx.lineTo(x + s, y);
      ctx.stroke();
      ctx.globalAlpha = 1;
    }

    // Term labels last, so no robot hides them: atom robot and window, e.g. "R1 G[7,10]".
    const perCell = new Map();
    ctx.font = '9px "DejaVu Sans", sans-serif';
    ctx.textAlign = 'left';
    ctx.textBaseline = 'top';
    for (const [a, text, colourText] of labelled) {
      const key = a[1] * cols + a[2];
      const n = perCell.get(key) || 0;
      perCell.set(key, n + 1);
      if (n >= 3) continue;
      const x = a[2] * cell + 2;
      const y = a[1] * cell + cell + 1 + n * 10;
      ctx.lineWidth = 3;
      ctx.strokeStyle = 'rgba(255,255,255,0.9)';
      ctx.strokeText(text, x, y);
      ctx.fillStyle = colourText;
      ctx.fillText(text, x, y);
    }
  }

  // ---- DOM: controls, the visible panels and the state mirror ----
  const stateBody = $('state').tBodies[0];
  const stateRows = [];
  const termCells = [];  // per term: [hidden cell, visible chip, its "when" span]
  const panelRows = [];
  const whereSpans = [];
  const fmtCell = (idx) => '(' + Math.floor(idx / cols) + ',' + (idx % cols) + ')';
  const units = (t) => {
    const u = t / tpu;
    return Number.isInteger(u) ? String(u) : u.toFixed(2);
  };

  function buildPanels() {
    $('title').textContent = 'Replay of ' + data.scenario;
    document.title = 'mitl replay: ' + data.scenario;
    $('subtitle').textContent = rows + 'x' + cols + ' grid, ' + N + ' robots, ' + T + ' ticks (' + tpu +
      ' per time unit), exchange ' + data.exchange + ', ' + data.metric + ' sensing';
    $('slider').max = String(T - 1);
    $('lasttick').textContent = String(T - 1);
    const speeds = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000];
    const want = Math.max(1, T / 40);  // the whole run in about 40 s
    speed = speeds.reduce((best, s) => (Math.abs(Math.log(s / want)) < Math.abs(Math.log(best / want)) ? s : best), 1);
    for (const s of speeds) {
      const o = document.createElement('option');
      o.value = String(s);
      o.textContent = s + ' ticks/s';
      if (s === speed) o.selected = true;
      $('speed').appendChild(o);
    }
    if (N > 40) $('trails').value = 'recent';
    buildLegend();

    const missions = $('missions');
    for (let i = 0; i < N; ++i) {
      const r = robots[i];
      const tr = document.createElement('tr');
      tr.dataset.robot = r.name;
      tr.dataset.colour = colour(i);
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = r.name;
      tr.appendChild(th);
      stateBody.appendChild(tr);
      stateRows.push(tr);

      const row = document.createElement('div');
      row.className = 'robot';
      row.dataset.i = String(i);
      const sw = document.createElement('span');
      sw.className = 'swatch' + (r.kind === 'agile' ? ' agile' : '');
      sw.style.background = colour(i);
      const nm = document.createElement('span');
      nm.className = 'name';
      nm.textContent = r.name;
      const where = document.createElement('span');
      where.className = 'where';
      row.append(sw, nm, where);
      const box = document.createElement('div');
      box.className = 'terms';
      if (r.kind === 'agile') box.textContent = '';
      else if (termsOf[i].length === 0) box.textContent = 'no mission';
      row.appendChild(box);
      row.addEventListener('click', () => select(selected === i ? -1 : i));
      missions.appendChild(row);
      panelRows.push(row);
      whereSpans.push(where);
    }
    terms.forEach((term, k) => {
      const td = document.createElement('td');
      td.dataset.term = term.term;
      td.dataset.termIndex = String(termsOf[term.robot].indexOf(k));
      td.dataset.decidedAt = String(term.decided_at);
      td.textContent = term.term;
      stateRows[term.robot].appendChild(td);
      const chip = document.createElement('div');
      chip.className = 'term';
      chip.appendChild(document.createTextNode(term.term + ' '));
      const when = document.createElement('span');
      when.className = 'when';
      chip.appendChild(when);
      panelRows[term.robot].querySelector('.terms').appendChild(chip);
      termCells.push([td, chip, when, '']);
    });
  }

  /** The legend's parts that depend on the trace: the collect and deliver entries name the agile
   * robot when there is one, a relay entry when the trace has relays, one entry per robot in its
   * colour (up to 24 robots; the missions panel has every robot's swatch too). */
  function buildLegend() {
    const agile = robots.filter((r) => r.kind === 'agile');
    const only = agile.length === 1 ? agile[0].name : null;
    $('legend-collect').lastChild.textContent = only ? 'collect (to ' + only + ')' : 'collect (to an agile robot)';
    $('legend-deliver').lastChild.textContent = only ? 'deliver (from ' + only + ')' : 'deliver (from an agile robot)';
    const legend = $('legend');
    if (hasRelays) {
      const li = document.createElement('li');
      li.id = 'legend-relay';
      li.className = 'relay-legend';
      li.innerHTML = '<svg viewBox="0 0 20 20" aria-hidden="true"><path d="M3 15 Q10 1 17 15" fill="none" stroke="' + RELAY +
        '" stroke-width="2.5"/><path d="M17 15 L12.5 12 L17.5 10 Z" fill="' + RELAY + '"/></svg>';
      li.appendChild(document.createTextNode('relay (agile to agile)'));
      legend.insertBefore(li, $('legend-deliver').nextSibling);
    }
    if (N > 24) return;
    for (let i = 0; i < N; ++i) {
      const li = document.createElement('li');
      li.className = 'robot-legend';
      li.dataset.robot = robots[i].name;
      li.dataset.colour = colour(i);
      const shape = robots[i].kind === 'agile' ? '<path d="M10 2 L18 10 L10 18 L2 10 Z"' : '<circle cx="10" cy="10" r="7"';
      li.innerHTML = '<svg viewBox="0 0 20 20" aria-hidden="true">' + shape + ' fill="' + colour(i) + '" stroke="#000"/></svg>';
      li.appendChild(document.createTextNode(robots[i].name + (robots[i].kind === 'agile' ? ' (agile)' : '')));
      legend.appendChild(li);
    }
  }

  // The task panel: per task [its <li>, its status chip, per request [<li>, state text]].
  const taskRows = [];
  const robotName = (i) => (i >= 0 ? robots[i].name : '?');
  const atTick = (t) => 'tick ' + t + ' (t=' + units(t) + ')';
  const TASK_LEGEND = [
    ['<circle cx="10" cy="10" r="7" fill="none" stroke="' + TASK + '" stroke-width="2.5"/>', 'task arrives (at its robot)'],
    ['<rect x="3" y="3" width="14" height="14" fill="' + TASK_FILL + '" stroke="' + TASK + '" stroke-width="3"/>', 'task cell, pending'],
    ['<rect x="3" y="5" width="14" height="10" fill="#fff" stroke="' + TASK + '" stroke-width="1.5"/><path d="M3 5 L10 11 L17 5" fill="none" stroke="' + TASK + '" stroke-width="1.5"/>', 'request waiting for collection'],
    ['<rect x="3" y="5" width="14" height="10" fill="' + TASK + '" stroke="#000" stroke-width="1.5"/><path d="M3 5 L10 11 L17 5" fill="none" stroke="#fff" stroke-width="1.5"/>', 'request carried (agile robot)'],
    ['<path d="M2 10 L18 10" stroke="' + TASK + '" stroke-width="2" stroke-dasharray="3 3"/>', 'carried request to its robot'],
  ];

  /** The task panel, the tasks' legend entries and counters; nothing for a trace without. */
  function buildTasks() {
    if (tasks.length === 0) return;
    $('subtitle').textContent += ', ' + tasks.length + ' online task' + (tasks.length === 1 ? '' : 's');
    for (const [id, label] of [['tasksarrived', 'tasks arrived'], ['inflight', 'requests en route']]) {
      const div = document.createElement('div');
      const dt = document.createElement('dt');
      dt.textContent = label;
      const dd = document.createElement('dd');
      const out = document.createElement('output');
      out.id = id;
      out.textContent = '0';
      dd.appendChild(out);
      div.append(dt, dd);
      $('counters').appendChild(div);
    }
    for (const [svg, label] of TASK_LEGEND) {
      const li = document.createElement('li');
      li.className = 'task-legend';
      li.innerHTML = '<svg viewBox="0 0 20 20" aria-hidden="true">' + svg + '</svg>';
      li.appendChild(document.createTextNode(label));
      $('legend').appendChild(li);
    }

    const box = document.createElement('section');
    box.id = 'tasks-box';
    box.setAttribute('aria-label', 'Online tasks');
    const h = document.createElement('h2');
    h.textContent = 'Online tasks';
    const hint = document.createElement('p');
    hint.className = 'hint';
    hint.textContent = 'Each task when its robot was given it, what became of its own part and of the requests it made ' +
      'of other robots (latency: from the task to the delivery). Click a task to go to its arrival.';
    const list = document.createElement('ol');
    list.id = 'tasks';
    tasks.forEach((task, k) => {
      const li = document.createElement('li');
      li.className = 'task';
      li.tabIndex = 0;
      li.setAttribute('role', 'button');
      li.title = 'Go to tick ' + task.at;
      li.dataset.index = String(k);
      li.dataset.at = String(task.at);
      li.dataset.robot = robotName(task.robot);
      li.dataset.takenAt = task.taken_at === null ? '' : String(task.taken_at);
      li.dataset.accepted = String(task.accepted);
      li.dataset.reason = task.reason;
      li.dataset.holds = String(task.holds);
      li.dataset.decidedAt = String(task.decided_at);

      const head = document.createElement('div');
      head.className = 'task-head';
      const when = document.createElement('span');
      when.className = 'when';
      when.textContent = 't=' + units(task.at) + ' (tick ' + task.at + ')';
      const sw = document.createElement('span');
      sw.className = 'swatch';
      if (task.robot >= 0) sw.style.background = colour(task.robot);
      const nm = document.createElement('span');
      nm.className = 'name';
      nm.textContent = robotName(task.robot);
      const status = document.createElement('span');
      status.className = 'task-status';
      head.append(when, sw, nm, status);

      const formula = document.createElement('div');
      formula.className = 'formula';
      formula.textContent = task.mission;

      const own = document.createElement('div');
      own.className = 'own';
      if (task.taken_at === null) {
        own.dataset.outcome = 'none';
        own.textContent = 'not given: the run ended before ' + robotName(task.robot) + ' acted';
      } else if (task.accepted) {
        own.dataset.outcome = 'taken';
        own.textContent = 'own part taken at ' + atTick(task.taken_at);
      } else {
        own.dataset.outcome = 'refused';
        own.textContent = 'own part refused at ' + atTick(task.taken_at) + ': ' + task.reason + (task.detail ? ' (' + task.detail + ')' : '');
      }
      li.append(head, formula, own);

      const reqRows = [];
      if (task.requests.length > 0) {
        const ul = document.createElement('ul');
        ul.className = 'requests';
        for (const q of task.requests) {
          const r = document.createElement('li');
          r.className = 'request';
          r.dataset.request = q.request;
          r.dataset.for = robotName(q.for);
          r.dataset.collected = q.collected === null ? '' : String(q.collected);
          r.dataset.delivered = q.delivered === null ? '' : String(q.delivered);
          r.dataset.answer = q.answer === null ? '' : q.answer.accepted ? 'accepted' : 'rejected';
          r.dataset.reason = q.answer === null ? '' : q.answer.reason;
          const latency = q.delivered !== null && task.taken_at !== null ? q.delivered - task.taken_at : null;
          r.dataset.latency = latency === null ? '' : String(latency);
          const what = document.createElement('div');
          what.className = 'formula';
          what.textContent = q.request + '  for ' + robotName(q.for);
          const life = document.createElement('div');
          const steps = [];
          steps.push(q.collected === null ? 'never collected'
            : 'collected at ' + atTick(q.collected) + (q.carriers.length > 0 ? ' by ' + robotName(q.carriers[0][1]) : ''));
          steps.push(q.delivered === null ? 'not delivered' : 'delivered at ' + atTick(q.delivered));
          if (q.answer !== null) {
            steps.push(q.answer.accepted ? 'accepted' : 'rejected: ' + q.answer.reason + (q.answer.detail ? ' (' + q.answer.detail + ')' : ''));
          } else if (q.delivered !== null) {
            steps.push('no answer recorded');
          }
          if (latency !== null) steps.push('latency ' + latency + ' ticks (' + units(latency) + ' time units)');
          life.textContent = steps.join(' \u00b7 ');
          const state = document.createElement('div');
          state.className = 'req-state';
          r.append(what, life, state);
          ul.appendChild(r);
          reqRows.push([r, state, '']);
        }
        li.appendChild(ul);
      }
      const go = (e) => {
        e.preventDefault();
        e.stopPropagation();
        seekTask(k);
      };
      li.addEventListener('click', go);
      li.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === ' ') go(e); });
      list.appendChild(li);
      taskRows.push([li, status, reqRows, '']);
    });
    box.append(h, hint, list);
    $('side').insertBefore(box, $('log-box'));
  }

  /** The task panel and counters at tick t, touching only what changed. */
  function updateTasks(t) {
    if (tasks.length === 0) return;
    let arrived = 0;
    let onTheWay = 0;
    tasks.forEach((task, k) => {
      if (task.at <= t) ++arrived;
      const [li, status, reqRows] = taskRows[k];
      const st = taskStatusAt(task, t);
      const arriving = t >= task.at && t < task.at + PULSE;
      const key = st + (arriving ? '!' : '');
      if (taskRows[k][3] !== key) {
        taskRows[k][3] = key;
        li.dataset.status = st;
        li.dataset.arriving = String(arriving);
        li.classList.toggle('arriving', arriving);
        status.dataset.status = st;
        status.textContent = st === 'upcoming' || st === 'pending' ? st : st + ' at tick ' + task.decided_at;
      }
      task.requests.forEach((q, n) => {
        const [state, holder] = requestAt(task, q, t);
        if (state === 'waiting' || state === 'carried') ++onTheWay;
        const row = reqRows[n];
        const rk = state + holder;
        if (row[2] === rk) return;
        row[2] = rk;
        row[0].dataset.state = state;
        row[0].dataset.holder = holder >= 0 ? robotName(holder) : '';
        row[1].textContent = state === 'none' ? '' : state === 'waiting' ? 'now: waiting at ' + robotName(holder)
          : state === 'carried' ? 'now: carried by ' + robotName(holder) : 'now: delivered to ' + robotName(holder);
      });
    });
    $('tasksarrived').textContent = String(arrived);
    $('inflight').textContent = String(onTheWay);
  }

  /** Clicking task k: seek to its arrival and single it out on the map (again: no longer). */
  function seekTask(k) {
    selectedTask = selectedTask === k ? -1 : k;
    taskRows.forEach((row, n) => row[0].classList.toggle('selected', n === selectedTask));
    if (tick === tasks[k].at) render();
    else setTick(tasks[k].at);
    if (!playing) writeHashSoon();
  }

  let lastLinksKey = null;
  let lastShownEnd = -1;
  const lastState = [];

  function describe(e) {
    const name = (i) => (i >= 0 ? robots[i].name : '?');
    const type = data.event_types[e[1]];
    switch (type) {
      case 'collect': return name(e[2]) + ' \u2192 ' + name(e[3]) + ': bundle #' + e[4] + ' collected (' + e[6] + ' request' + (e[6] === 1 ? '' : 's') + ')';
      case 'deliver': return name(e[2]) + ' \u2192 ' + name(e[3]) + ': bundle #' + e[4] + ' delivered (' + e[6] + ' request' + (e[6] === 1 ? '' : 's') + ')';
      case 'relay': return name(e[2]) + ' \u2192 ' + name(e[3]) + ': relay #' + e[4] + ' handed over (' + e[6] + ' request' + (e[6] === 1 ? '' : 's') + ')';
      case 'ack': return name(e[2]) + ' \u2192 ' + name(e[3]) + ': ack of #' + e[6];
      case 'lost': return name(e[2]) + ' \u2192 ' + name(e[3]) + ': #' + e[4] + ' lost (' + e[5] + ')';
      case 'invalid_message': return name(e[2]) + ': invalid message (' + e[5] + ')';
      case 'plan': return name(e[2]) + ' planned: ' + e[4];
      case 'no_solution': return name(e[2]) + ': no solution (' + e[4] + ')';
      case 'replan': return name(e[2]) + ' replanned: ' + e[5] + ' of ' + e[6] + ' request' + (e[6] === 1 ? '' : 's') + ' accepted';
      // A task's row: the task first, then the requests it produced (all handed on).
      case 'task': return name(e[2]) + ' given a task: own part ' + (e[3] ? 'taken' : 'refused') + ', ' + (e[6] - 1) + ' request' + (e[6] === 2 ? '' : 's') + ' for others';
      case 'drop': return name(e[2]) + ' dropped (' + e[3] + ')';
      case 'invalid_move': return name(e[2]) + ': move refused (' + e[3] + ')';
      default: return type;
    }
  }

  function updateDom(t, active) {
    $('tick').value = String(t);
    $('tick').textContent = String(t);
    $('slider').value = String(t);
    $('units').textContent = '(t = ' + units(t) + ' time units)';
    const upto = eventsUpTo(t);
    $('collected').textContent = String(cumCollected[upto]);
    $('delivered').textContent = String(cumDelivered[upto]);
    $('lost').textContent = String(cumLost[upto]);
    let nDropped = 0;
    while (nDropped < dropTicks.length && dropTicks[nDropped] <= t) ++nDropped;
    $('dropped').textContent = String(nDropped);
    $('linkcount').textContent = String(active.length);

    for (let i = 0; i < N; ++i) {
      const c = cellAt(i, t);
      const gone = dropped(i, t);
      const key = c * 2 + (gone ? 1 : 0);
      if (lastState[i] === key) continue;
      lastState[i] = key;
      const tr = stateRows[i];
      tr.dataset.row = String(Math.floor(c / cols));
      tr.dataset.col = String(c % cols);
      tr.dataset.dropped = gone ? 'true' : 'false';
      whereSpans[i].textContent = (robots[i].kind === 'agile' ? 'agile' : robots[i].region) + ', at ' + fmtCell(c) +
        (gone ? ', dropped at tick ' + robots[i].drop : '');
      panelRows[i].classList.toggle('dropped', gone);
    }
    terms.forEach((term, k) => {
      const st = statusAt(term, t);
      const cells = termCells[k];
      if (cells[3] === st) return;
      cells[3] = st;
      cells[0].dataset.termStatus = st;
      cells[1].dataset.status = st;
      cells[2].textContent = st === 'pending' ? '' : st + ' at tick ' + term.decided_at;
    });

    const linksKey = active.join(',');
    if (linksKey !== lastLinksKey) {
      lastLinksKey = linksKey;
      const ul = $('links');
      ul.textContent = '';
      for (const k of active) {
        const li = document.createElement('li');
        li.dataset.a = robots[L[k]].name;
        li.dataset.b = robots[L[k + 1]].name;
        li.dataset.since = String(L[k + 2]);
        li.dataset.until = String(L[k + 3]);
        li.textContent = robots[L[k]].name + ' \u2014 ' + robots[L[k + 1]].name;
        ul.appendChild(li);
      }
    }

    // The relays of this tick (every copy, as the trace has them), for tests.
    const relayList = $('relays');
    relayList.textContent = '';
    for (let k = eventsUpTo(t - 1); k < events.length && evTick[k] <= t; ++k) {
      const e = events[k];
      if (e[1] !== EV.relay || e[0] !== t) continue;
      const li = document.createElement('li');
      li.dataset.tick = String(e[0]);
      li.dataset.from = robotName(e[2]);
      li.dataset.to = robotName(e[3]);
      li.dataset.seq = String(e[4]);
      li.dataset.first = String(e[5] === 1);
      li.dataset.requests = String(e[6]);
      li.textContent = describe(e);
      relayList.appendChild(li);
    }

    // The latest dozen log-worthy events at or before t.
    let lo = 0;
    let hi = shown.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (evTick[shown[mid]] <= t) lo = mid + 1; else hi = mid;
    }
    if (lo !== lastShownEnd) {
      lastShownEnd = lo;
      const log = $('log');
      log.textContent = '';
      log.start = lo;
      for (let k = lo - 1; k >= Math.max(0, lo - 12); --k) {
        const e = events[shown[k]];
        const li = document.createElement('li');
        if (e[0] === t) li.className = 'now';
        const when = document.createElement('span');
        when.className = 't';
        when.textContent = 'tick ' + e[0] + ': ';
        li.append(when, document.createTextNode(describe(e)));
        log.appendChild(li);
      }
    }
  }

  function render() {
    const active = linksAt(tick);
    draw(tick, active);
    updateDom(tick, active);
    updateTasks(tick);
  }

  function select(i) {
    selected = i;
    panelRows.forEach((row, k) => row.classList.toggle('selected', k === i));
    if (i >= 0) panelRows[i].scrollIntoView({ block: 'nearest' });
    render();
  }

  // ---- time ----
  let hashTimer = 0;
  function writeHashSoon() {
    // Debounced: browsers throttle history updates made on every slider step.
    clearTimeout(hashTimer);
    hashTimer = setTimeout(() => {
      try { history.replaceState(null, '', '#t=' + tick); } catch (err) { /* file:// may refuse */ }
    }, 250);
  }
  function setTick(t) {
    const nt = clampTick(t);
    if (nt === tick) return;
    tick = nt;
    render();
    if (!playing) writeHashSoon();
  }
  function frame(now) {
    if (!playing) return;
    carry += ((now - lastFrame) / 1000) * speed;
    lastFrame = now;
    const step = Math.floor(carry);
    if (step > 0) {
      carry -= step;
      setTick(tick + step);
      if (tick >= T - 1) { pause(); return; }
    }
    requestAnimationFrame(frame);
  }
  function play() {
    if (tick >= T - 1) setTick(0);
    playing = true;
    carry = 0;
    lastFrame = performance.now();
    $('play').textContent = '\u2016 Pause';
    requestAnimationFrame(frame);
  }
  function pause() {
    playing = false;
    $('play').textContent = '\u25B6 Play';
    writeHashSoon();
  }
  const toggle = () => (playing ? pause() : play());
  const stepBy = (d) => { pause(); setTick(tick + d); };

  function hashTick() {
    const m = /(?:^#|[#&?])t=(\d+)/.exec(window.location.hash);
    return m ? clampTick(parseInt(m[1], 10)) : null;
  }

  // ---- wiring ----
  buildPanels();
  buildTasks();
  layout();
  const start = hashTick();
  tick = start === null ? 0 : start;
  render();

  $('play').addEventListener('click', toggle);
  $('prev').addEventListener('click', () => stepBy(-1));
  $('next').addEventListener('click', () => stepBy(1));
  $('first').addEventListener('click', () => { pause(); setTick(0); });
  $('last').addEventListener('click', () => { pause(); setTick(T - 1); });
  $('slider').addEventListener('input', (e) => { if (playing) pause(); setTick(Number(e.target.value)); });
  $('speed').addEventListener('change', (e) => { speed = Number(e.target.value); carry = 0; });
  for (const id of ['trails', 'ranges', 'labels']) $(id).addEventListener('change', render);
  window.addEventListener('hashchange', () => {
    const t = hashTick();
    if (t !== null) { pause(); setTick(t); }
  });
  window.addEventListener('resize', () => { layout(); render(); });
  document.addEventListener('keydown', (e) => {
    const tag = e.target && e.target.tagName;
    if (tag === 'SELECT' || (tag === 'INPUT' && e.target.type !== 'range' && e.target.type !== 'checkbox')) return;
    const big = e.shiftKey ? 10 : 1;
    if (e.key === 'ArrowLeft') stepBy(-big);
    else if (e.key === 'ArrowRight') stepBy(big);
    else if (e.key === 'Home') { pause(); setTick(0); }
    else if (e.key === 'End') { pause(); setTick(T - 1); }
    else if (e.key === ' ') toggle();
    else return;
    e.preventDefault();
  });
  canvas.addEventListener('click', (e) => {
    const box = canvas.getBoundingClientRect();
    const x = (e.clientX - box.left - pad) / cell;
    const y = (e.clientY - box.top - pad) / cell;
    let best = -1;
    let bestD = 1.5;
    for (let i = 0; i < N; ++i) {
      const c = cellAt(i, tick);
      const d = Math.hypot((c % cols) + 0.5 - x, Math.floor(c / cols) + 0.5 - y);
      if (d < bestD) { bestD = d; best = i; }
    }
    select(best === selected ? -1 : best);
  });
  // For load-time checks (docs/replay/): milliseconds from navigation to the first frame.
  document.documentElement.dataset.loadMs = performance.now().toFixed(0);
  document.documentElement.dataset.ready = 'true';
}());
