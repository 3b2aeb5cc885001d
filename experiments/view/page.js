// The replay page of `btit view` (docs/RECORDING.md): decodes the recordings embedded in the
// page, replays their events and draws the world, the samples, both trees, the invalid edges,
// the incumbent, the queue tops and the termination checks at any step.
'use strict';

(function () {
  const COLORS = {
    forward: '#1f5fd6', backward: '#e8590c', invalid: '#d62728', incumbent: '#14a34a',
    sample: '#8a8f98', obstacle: '#7f8c99', obstacleEdge: '#2c3e50', start: '#1a9e3a',
    goal: '#c0392b', expanded: '#000000', meeting: '#d01fd0',
  };
  const EV = {
    VERTEX: 1, BATCH: 2, PRUNED: 3, SEARCH_START: 4, TREE_CLEAR: 5, EXPAND: 6, EDGE: 7,
    REACH: 8, DETACH: 9, MEET: 10, INCUMBENT: 11, CHECK_BEFORE: 12, CHECK_AFTER: 13,
    SEARCH_END: 14,
  };
  const EVENT_NAMES = ['', 'vertex', 'batch', 'pruned', 'search-start', 'tree-clear', 'expand',
    'edge', 'reach', 'detach', 'meet', 'incumbent', 'check-before', 'check-after', 'search-end'];
  const NO_VERTEX = 0xFFFFFFFF;
  const SIDES = ['F', 'B'];
  // Above this many tree edges a pane draws thinner lines and smaller samples (all data kept).
  const LARGE_TREE = 3000;

  // Numbers as C's %g with 6 significant digits (what `btit plan` prints).
  function fmt(x) {
    if (x === undefined || x === null) return '-';
    if (Number.isNaN(x)) return 'nan';
    if (!Number.isFinite(x)) return x > 0 ? 'inf' : '-inf';
    return String(Number(x.toPrecision(6)));
  }

  function lowerBound(sorted, value) {  // first index whose element is >= value
    let lo = 0, hi = sorted.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (sorted[mid] < value) lo = mid + 1; else hi = mid;
    }
    return lo;
  }
  // The last element below limit, or -1.
  function lastBelow(sorted, limit) {
    const k = lowerBound(sorted, limit) - 1;
    return k >= 0 ? sorted[k] : -1;
  }

  function base64Bytes(text) {
    const binary = atob(text.replace(/\s+/g, ''));
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }

  async function gunzip(bytes) {
    if (bytes[0] !== 0x1f || bytes[1] !== 0x8b) return bytes.buffer;
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
    return new Response(stream).arrayBuffer();
  }

  // Growable list of event indices.
  class IndexList {
    constructor() { this.data = new Int32Array(256); this.length = 0; }
    push(i) {
      if (this.length === this.data.length) {
        const grown = new Int32Array(this.data.length * 2);
        grown.set(this.data);
        this.data = grown;
      }
      this.data[this.length++] = i;
    }
    done() { return this.data.subarray(0, this.length); }
  }

  // The recording's stream -> header and event columns (docs/RECORDING.md "The file").
  function parseRecording(buffer, name) {
    const u8 = new Uint8Array(buffer);
    const dv = new DataView(buffer);
    const magic = 'BTITREC\n';
    for (let k = 0; k < 8; ++k) {
      if (u8[k] !== magic.charCodeAt(k)) throw new Error(name + ': not a btit recording');
    }
    const version = dv.getUint32(8, true);
    if (version !== 1) throw new Error(name + ': recording version ' + version + ' (this page reads 1)');
    const headerLength = dv.getUint32(12, true);
    const header = JSON.parse(new TextDecoder().decode(u8.subarray(16, 16 + headerLength)));
    const n = header.events, vertices = header.vertices;
    const r = {
      name, header, n, vertices, dv, strings: header.strings,
      type: new Uint8Array(n), flags: new Uint8Array(n), a: new Uint32Array(n),
      b: new Uint32Array(n), x: new Float64Array(n), y: new Float64Array(n),
      z: new Float64Array(n), offset: new Uint32Array(n),
      states: new Array(vertices),
    };
    const lists = {};
    for (const key of ['expandF', 'expandB', 'batch', 'incumbent', 'meet', 'checkBefore',
      'check', 'edge', 'invalid', 'timed', 'searchStart', 'searchEnd', 'pruned']) {
      lists[key] = new IndexList();
    }
    let at = 16 + headerLength;
    for (let i = 0; i < n; ++i) {
      if (at >= u8.length) throw new Error(name + ': event ' + i + ' missing');
      const t = u8[at];
      r.type[i] = t;
      r.offset[i] = at;
      ++at;
      switch (t) {
        case EV.VERTEX: {
          const id = dv.getUint32(at, true);
          const dim = dv.getUint16(at + 4, true);
          const state = new Float64Array(dim);
          for (let k = 0; k < dim; ++k) state[k] = dv.getFloat64(at + 6 + 8 * k, true);
          r.a[i] = id;
          r.states[id] = state;
          at += 6 + 8 * dim;
          break;
        }
        case EV.BATCH:
          r.a[i] = dv.getUint32(at, true);
          r.x[i] = dv.getFloat64(at + 4, true);
          r.y[i] = dv.getFloat64(at + 12, true);
          r.z[i] = dv.getFloat64(at + 20, true);
          r.b[i] = dv.getUint32(at + 28, true);
          lists.batch.push(i);
          lists.timed.push(i);
          at += 32;
          break;
        case EV.PRUNED:
          r.a[i] = dv.getUint32(at, true);
          lists.pruned.push(i);
          at += 4;
          break;
        case EV.SEARCH_START:
          r.x[i] = dv.getFloat64(at, true);
          lists.searchStart.push(i);
          at += 8;
          break;
        case EV.TREE_CLEAR:
          r.flags[i] = u8[at];
          at += 1;
          break;
        case EV.EXPAND:
          r.flags[i] = u8[at];
          r.a[i] = dv.getUint32(at + 1, true);
          r.x[i] = dv.getFloat64(at + 5, true);
          r.y[i] = dv.getFloat64(at + 13, true);
          ((r.flags[i] & 1) ? lists.expandB : lists.expandF).push(i);
          at += 21;
          break;
        case EV.EDGE:
          r.flags[i] = u8[at];
          r.a[i] = dv.getUint32(at + 1, true);
          r.b[i] = dv.getUint32(at + 5, true);
          lists.edge.push(i);
          if ((r.flags[i] & 2) === 0) lists.invalid.push(i);
          at += 9;
          break;
        case EV.REACH:
          r.flags[i] = u8[at];
          r.a[i] = dv.getUint32(at + 1, true);
          r.b[i] = dv.getUint32(at + 5, true);
          r.x[i] = dv.getFloat64(at + 9, true);
          at += 17;
          break;
        case EV.DETACH:
          r.flags[i] = u8[at];
          r.a[i] = dv.getUint32(at + 1, true);
          at += 5;
          break;
        case EV.MEET:
          r.flags[i] = u8[at];
          r.a[i] = dv.getUint32(at + 1, true);
          r.b[i] = dv.getUint32(at + 5, true);
          r.x[i] = dv.getFloat64(at + 9, true);
          if (r.flags[i] & 2) lists.meet.push(i);
          at += 17;
          break;
        case EV.INCUMBENT: {
          r.x[i] = dv.getFloat64(at, true);
          r.y[i] = dv.getFloat64(at + 8, true);
          const count = dv.getUint32(at + 16, true);
          r.a[i] = count;
          lists.incumbent.push(i);
          lists.timed.push(i);
          at += 20 + 4 * count;
          break;
        }
        case EV.CHECK_BEFORE:
        case EV.CHECK_AFTER: {
          const f = u8[at];
          r.flags[i] = f;
          at += 1;
          if (t === EV.CHECK_BEFORE) {
            r.a[i] = dv.getUint32(at, true);
            r.b[i] = dv.getUint32(at + 4, true);
            r.x[i] = dv.getFloat64(at + 8, true);
            r.y[i] = dv.getFloat64(at + 16, true);
            at += 24;
            lists.checkBefore.push(i);
          }
          r.z[i] = dv.getFloat64(at, true);
          at += 8;
          if (f & 2) at += 2;
          const count = u8[at];
          at += 1 + 10 * count;
          lists.check.push(i);
          break;
        }
        case EV.SEARCH_END:
          r.a[i] = dv.getUint16(at, true);
          lists.searchEnd.push(i);
          at += 2;
          break;
        default:
          throw new Error(name + ': unknown event code ' + t + ' at event ' + i);
      }
    }
    if (at !== u8.length) throw new Error(name + ': ' + (u8.length - at) + ' bytes after the last event');
    for (const key of Object.keys(lists)) r[key] = lists[key].done();
    return r;
  }

  // The variable part of a check event: its stop reason and named values.
  function checkDetails(r, i) {
    const dv = r.dv;
    let at = r.offset[i] + 2 + (r.type[i] === EV.CHECK_BEFORE ? 24 : 0) + 8;
    let stop = null;
    if (r.flags[i] & 2) { stop = r.strings[dv.getUint16(at, true)]; at += 2; }
    const count = dv.getUint8(at);
    at += 1;
    const values = [];
    for (let k = 0; k < count; ++k) {
      values.push([r.strings[dv.getUint16(at, true)], dv.getFloat64(at + 2, true)]);
      at += 10;
    }
    return { stop, values };
  }

  function incumbentPath(r, i) {
    const base = r.offset[i] + 1 + 20;
    const path = [];
    for (let k = 0; k < r.a[i]; ++k) path.push(r.dv.getUint32(base + 4 * k, true));
    return path;
  }

  // The state the events build up to a position: which vertices are in the graph and both
  // trees' parents (-1: not in the tree, -2: a root).
  class ReplayState {
    constructor(vertices) {
      this.pos = 0;
      this.alive = new Uint8Array(vertices);
      this.parent = [new Int32Array(vertices).fill(-1), new Int32Array(vertices).fill(-1)];
    }
    copyFrom(other) {
      this.pos = other.pos;
      this.alive.set(other.alive);
      this.parent[0].set(other.parent[0]);
      this.parent[1].set(other.parent[1]);
    }
    apply(r, i) {
      switch (r.type[i]) {
        case EV.VERTEX: this.alive[r.a[i]] = 1; break;
        case EV.PRUNED: this.alive[r.a[i]] = 0; break;
        case EV.TREE_CLEAR: this.parent[r.flags[i] & 1].fill(-1); break;
        case EV.REACH: this.parent[r.flags[i] & 1][r.a[i]] = r.b[i] === NO_VERTEX ? -2 : r.b[i]; break;
        case EV.DETACH: this.parent[r.flags[i] & 1][r.a[i]] = -1; break;
        default: break;
      }
    }
  }

  // Box outlines in the views' projections.
  function convexHull(points) {
    const pts = points.slice().sort((p, q) => p[0] - q[0] || p[1] - q[1]);
    if (pts.length < 3) return pts;
    const turn = (o, p, q) => (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]);
    const half = (list) => {
      const out = [];
      for (const p of list) {
        while (out.length >= 2 && turn(out[out.length - 2], out[out.length - 1], p) <= 0) out.pop();
        out.push(p);
      }
      out.pop();
      return out;
    };
    return half(pts).concat(half(pts.slice().reverse()));
  }

  function boxOutline(box, i, j, dimension) {
    const c = box.center, s = box.size, R = box.rotation;  // R row-major, box frame -> world
    const corners = [];
    const zs = dimension === 2 ? [0] : [-1, 1];
    for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of zs) {
      const local = [sx * s[0] / 2, sy * s[1] / 2, sz * s[2] / 2];
      const world = [0, 1, 2].map((r) => c[r] + R[3 * r] * local[0] + R[3 * r + 1] * local[1] +
        R[3 * r + 2] * local[2]);
      corners.push([world[i], world[j]]);
    }
    return convexHull(corners);
  }

  class View {
    constructor(pane, axes, caption) {
      this.pane = pane;
      this.axes = axes;
      const figure = document.createElement('figure');
      this.canvas = document.createElement('canvas');
      this.canvas.className = 'view';
      figure.appendChild(this.canvas);
      const label = document.createElement('figcaption');
      label.textContent = caption;
      figure.appendChild(label);
      pane.viewsElement.appendChild(figure);
      const p = pane.problem;
      const [i, j] = axes;
      this.lo = [p.bounds.lower[i], p.bounds.lower[j]];
      this.hi = [p.bounds.upper[i], p.bounds.upper[j]];
      this.outlines = p.boxes.map((box) => boxOutline(box, i, j, p.position_dimension));
    }
    resize() {
      const ratio = window.devicePixelRatio || 1;
      const width = Math.max(200, this.canvas.clientWidth || 400);
      const aspect = (this.hi[1] - this.lo[1]) / (this.hi[0] - this.lo[0]);
      const height = Math.max(120, Math.round(width * aspect));
      this.canvas.style.height = height + 'px';
      this.canvas.width = Math.round(width * ratio);
      this.canvas.height = Math.round(height * ratio);
      const pad = 6 * ratio;
      this.scale = Math.min((this.canvas.width - 2 * pad) / (this.hi[0] - this.lo[0]),
        (this.canvas.height - 2 * pad) / (this.hi[1] - this.lo[1]));
      this.ox = pad - this.lo[0] * this.scale;
      this.oy = this.canvas.height - pad + this.lo[1] * this.scale;
      this.ratio = ratio;
    }
    X(u) { return this.ox + u * this.scale; }
    Y(v) { return this.oy - v * this.scale; }
  }

  class Pane {
    constructor(index, recording, container) {
      this.index = index;
      this.r = recording;
      this.header = recording.header;
      this.problem = recording.header.problem;
      this.playing = false;
      this.drawTimes = [];
      this.build(container);
      this.prepare();
      this.seek(0);
    }

    element(tag, className, text) {
      const e = document.createElement(tag);
      if (className) e.className = className;
      if (text !== undefined) e.textContent = text;
      return e;
    }

    build(container) {
      const id = 'p' + this.index;
      const h = this.header;
      const root = this.element('section', 'pane');
      root.id = 'pane' + this.index;
      root.appendChild(this.element('h2', null, (h.planner || 'planner') + ' — ' + this.r.name));
      const world = (this.problem.world && this.problem.world.name) || '';
      root.appendChild(this.element('div', 'subtitle',
        [this.problem.system, world, h.seed !== undefined ? 'seed ' + h.seed : '',
          h.time_limit !== undefined ? 'limit ' + h.time_limit + ' s' : '',
          this.r.n + ' events', h.recorded_as === 'snapshots' ? 'graph snapshots (PlannerData)' : '',
          h.truncated ? 'TRUNCATED' : ''].filter((s) => s).join(' · ')));
      this.viewsElement = this.element('div', 'views');
      root.appendChild(this.viewsElement);
      const controls = this.element('div', 'controls');
      const button = (label, title, action, suffix) => {
        const b = this.element('button', null, label);
        b.title = title;
        b.id = id + '-' + suffix;
        b.addEventListener('click', () => { this.stop(); action(); this.changed(); });
        controls.appendChild(b);
        return b;
      };
      this.slider = this.element('input');
      this.slider.type = 'range';
      this.slider.min = 0;
      this.slider.max = this.r.n;
      this.slider.value = 0;
      this.slider.id = id + '-slider';
      this.slider.addEventListener('input', () => { this.seek(Number(this.slider.value)); this.changed(); });
      controls.appendChild(this.slider);
      button('start', 'the start', () => this.seek(0), 'start');
      button('◀ batch', 'previous batch', () => this.stepBatch(-1), 'batch-back');
      button('◀ exp', 'previous expansion', () => this.stepExpansion(-1), 'exp-back');
      this.playButton = this.element('button', null, '▶ play');
      this.playButton.id = id + '-play';
      this.playButton.addEventListener('click', () => this.toggle());
      controls.appendChild(this.playButton);
      button('exp ▶', 'next expansion', () => this.stepExpansion(1), 'exp-next');
      button('batch ▶', 'next batch', () => this.stepBatch(1), 'batch-next');
      button('end', 'the end', () => this.seek(this.r.n), 'end');
      button('first meeting', 'the step of the first improving meeting', () => this.seek(this.firstMeetingStep), 'first-meeting');
      button('next incumbent', 'the step of the next incumbent', () => this.nextIncumbent(), 'next-incumbent');
      this.speed = this.element('select');
      this.speed.id = id + '-speed';
      this.speed.title = 'expansions per frame while playing';
      const total = this.r.expandF.length + this.r.expandB.length;
      const wanted = Math.max(1, total / 1800);  // about 30 s at 60 frames per second
      let chosen = null;
      for (const v of [1, 5, 25, 100, 500, 2500, 10000]) {
        const o = this.element('option', null, v + ' exp/frame');
        o.value = v;
        if (chosen === null && v >= wanted) { chosen = v; o.selected = true; }
        this.speed.appendChild(o);
      }
      controls.appendChild(this.speed);
      const label = this.element('label', null, ' every invalid edge so far');
      this.allInvalid = this.element('input');
      this.allInvalid.type = 'checkbox';
      this.allInvalid.id = id + '-all-invalid';
      this.allInvalid.title = 'draw every invalid edge found so far, not only the current search\'s';
      this.allInvalid.addEventListener('change', () => { this.dirty = true; scheduleDraw(); });
      label.prepend(this.allInvalid);
      controls.appendChild(label);
      root.appendChild(controls);
      this.panel = this.element('div', 'panel');
      this.fields = {};
      for (const [key, label] of [['step', 'step'], ['event', 'event'], ['time', 'time'],
        ['batch', 'batch'], ['graph', 'graph'], ['search', 'search'],
        ['expansions', 'expansions'], ['edges', 'edges checked'], ['cost', 'incumbent C'],
        ['costFull', 'C exactly'], ['incumbentStep', 'incumbent at'], ['meeting', 'meeting'],
        ['tops', 'queue tops'], ['check', 'termination'], ['decision', 'decision']]) {
        this.panel.appendChild(this.element('div', 'k', label));
        const v = this.element('div', 'v');
        v.id = id + '-' + key.replace(/[A-Z]/g, (c) => '-' + c.toLowerCase());
        this.panel.appendChild(v);
        this.fields[key] = v;
      }
      root.appendChild(this.panel);
      const details = this.element('details');
      details.appendChild(this.element('summary', null, 'parameters and outcome'));
      details.appendChild(this.element('pre', null, JSON.stringify({
        parameters: h.parameters, outcome: h.outcome, problem_file: h.problem_file,
      }, null, 1)));
      root.appendChild(details);
      root.addEventListener('mouseenter', () => { activePane = this; });
      container.appendChild(root);
      this.root = root;
      const p = this.problem;
      this.views = p.position_dimension === 3
        ? [new View(this, [0, 1], 'top view (x-y)'), new View(this, [0, 2], 'side view (x-z)')]
        : [new View(this, [0, 1], 'plan view (x-y)')];
    }

    prepare() {
      const r = this.r;
      const V = r.vertices;
      this.px = new Float32Array(V);
      this.py = new Float32Array(V);
      this.pz = new Float32Array(V);
      for (let v = 0; v < V; ++v) {
        const s = r.states[v];
        if (!s) continue;
        this.px[v] = s[0];
        this.py[v] = s[1];
        this.pz[v] = s.length > 2 && this.problem.position_dimension === 3 ? s[2] : 0;
      }
      // Checkpoints of the replay every `period` events (at most 64), so that a move backwards
      // replays at most one period.
      this.period = Math.max(32768, Math.ceil(r.n / 64));
      this.checkpoints = [];
      const s = new ReplayState(V);
      this.addedInBatch = new Map();
      let lastBatch = -1;
      for (let i = 0; i < r.n; ++i) {
        if (i % this.period === 0) {
          const c = new ReplayState(V);
          c.copyFrom(s);
          this.checkpoints.push(c);
        }
        if (r.type[i] === EV.BATCH) lastBatch = i;
        if (r.type[i] === EV.VERTEX && lastBatch >= 0) {
          this.addedInBatch.set(lastBatch, (this.addedInBatch.get(lastBatch) || 0) + 1);
        }
        s.apply(r, i);
        s.pos = i + 1;
      }
      if (this.checkpoints.length === 0) this.checkpoints.push(new ReplayState(V));
      this.state = new ReplayState(V);
      this.state.copyFrom(this.checkpoints[0]);
      // The first improving meeting that made an incumbent (a lazy search's first candidate may
      // be rejected), else the first improving meeting, else the first incumbent.
      let firstMeeting = -1;
      for (let k = 0; k < r.meet.length && firstMeeting < 0; ++k) {
        if (r.meet[k] > 0 && r.type[r.meet[k] - 1] === EV.INCUMBENT) firstMeeting = r.meet[k];
      }
      if (firstMeeting < 0) firstMeeting = r.meet.length > 0 ? r.meet[0] : (r.incumbent.length > 0 ? r.incumbent[0] : -1);
      this.firstMeetingStep = firstMeeting >= 0 ? firstMeeting + 1 : 0;
      this.trajectories = this.header.trajectories || [];
    }

    // Moves the replay to position p: the first p events applied.
    seek(p) {
      const r = this.r;
      p = Math.max(0, Math.min(r.n, Math.round(p)));
      const s = this.state;
      // From the last checkpoint at or before p, unless the replay already stands between it
      // and p.
      const c = this.checkpoints[Math.min(this.checkpoints.length - 1, Math.floor(p / this.period))];
      if (p < s.pos || c.pos > s.pos) s.copyFrom(c);
      for (let i = s.pos; i < p; ++i) s.apply(r, i);
      s.pos = p;
      this.slider.value = p;
      this.dirty = true;
      scheduleDraw();
    }

    position() { return this.state.pos; }

    // The planning time at the current position: that of the last timed event applied.
    time() {
      const i = lastBelow(this.r.timed, this.state.pos);
      return i >= 0 ? (this.r.type[i] === EV.BATCH ? this.r.x[i] : this.r.y[i]) : 0;
    }

    // The position after the last event whose time is <= t.
    positionAtTime(t) {
      const timed = this.r.timed;
      let best = 0;
      for (let k = 0; k < timed.length; ++k) {
        const i = timed[k];
        const ti = this.r.type[i] === EV.BATCH ? this.r.x[i] : this.r.y[i];
        if (ti > t) break;
        best = i + 1;
      }
      if (best > 0) {
        const next = lowerBound(timed, best);
        best = next < timed.length ? timed[next] : this.r.n;
      }
      return best;
    }

    allExpansions() {
      if (!this.expansions) {
        const all = Array.from(this.r.expandF).concat(Array.from(this.r.expandB));
        all.sort((p, q) => p - q);
        this.expansions = Int32Array.from(all);
      }
      return this.expansions;
    }

    // To the step after the next (direction 1) or the previous (-1) event of a sorted list.
    stepAlong(list, direction) {
      const pos = this.state.pos;
      if (direction > 0) {
        const k = lowerBound(list, pos);
        this.seek(k < list.length ? list[k] + 1 : this.r.n);
      } else {
        const k = lowerBound(list, pos - 1) - 1;
        this.seek(k >= 0 ? list[k] + 1 : 0);
      }
    }

    stepExpansion(direction) { this.stepAlong(this.allExpansions(), direction); }

    stepBatch(direction) { this.stepAlong(this.r.batch, direction); }

    // The step of incumbent event i: with the meeting that made it, which follows it.
    incumbentStep(i) {
      const r = this.r;
      return i + 1 < r.n && r.type[i + 1] === EV.MEET && (r.flags[i + 1] & 2) ? i + 2 : i + 1;
    }

    nextIncumbent() {
      const list = this.r.incumbent;
      const k = lowerBound(list, this.state.pos);
      if (k < list.length) this.seek(this.incumbentStep(list[k]));
    }

    toggle() {
      if (this.playing) { this.stop(); return; }
      if (this.state.pos >= this.r.n) this.seek(0);
      this.playing = true;
      this.playButton.textContent = '⏸ pause';
      const frame = () => {
        if (!this.playing) return;
        const list = this.allExpansions();
        const k = lowerBound(list, this.state.pos) + Number(this.speed.value) - 1;
        this.seek(k < list.length ? list[k] + 1 : this.r.n);
        this.changed();
        if (this.state.pos >= this.r.n) { this.stop(); return; }
        requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
    }

    stop() {
      this.playing = false;
      this.playButton.textContent = '▶ play';
    }

    // A user moved this pane: the others follow when linked by time.
    changed() {
      if (!document.getElementById('link-time').checked) return;
      const t = this.time();
      for (const other of panes) {
        if (other !== this) other.seek(other.positionAtTime(t));
      }
    }

    // The last event of a list before the current position, within the current search
    // (-1 when the search has none yet).
    lastInSearch(list) {
      const i = lastBelow(list, this.state.pos);
      const start = lastBelow(this.r.searchStart, this.state.pos);
      return i > start ? i : -1;
    }

    describeEvent(i) {
      const r = this.r;
      if (i < 0) return 'nothing yet';
      const side = SIDES[r.flags[i] & 1];
      const name = EVENT_NAMES[r.type[i]];
      switch (r.type[i]) {
        case EV.VERTEX: return name + ' ' + r.a[i];
        case EV.BATCH: return 'batch ' + r.a[i] + ' begins';
        case EV.PRUNED: return 'vertex ' + r.a[i] + ' pruned';
        case EV.SEARCH_START: return 'a search starts, C0 = ' + fmt(r.x[i]);
        case EV.TREE_CLEAR: return side + ' tree cleared';
        case EV.EXPAND: return side + ' expands ' + r.a[i] + ' (g ' + fmt(r.x[i]) + ', key ' + fmt(r.y[i]) + ')';
        case EV.EDGE: return side + ' checks edge ' + r.a[i] + ' → ' + r.b[i] + ': ' + ((r.flags[i] & 2) ? 'valid' : 'INVALID');
        case EV.REACH: return side + ' tree: ' + r.a[i] + ' below ' + (r.b[i] === NO_VERTEX ? 'none (root)' : r.b[i]) + ', g ' + fmt(r.x[i]);
        case EV.DETACH: return side + ' tree loses ' + r.a[i];
        case EV.MEET: return side + ' meets the other tree at ' + r.b[i] + ' (from ' + (r.a[i] === NO_VERTEX ? '-' : r.a[i]) + '), cost ' + fmt(r.x[i]) + ((r.flags[i] & 2) ? ', improving' : '');
        case EV.INCUMBENT: return 'new incumbent, cost ' + fmt(r.x[i]);
        case EV.CHECK_BEFORE:
        case EV.CHECK_AFTER: {
          const d = checkDetails(r, i);
          return 'termination check ' + (r.type[i] === EV.CHECK_BEFORE ? 'before' : 'after') + ' an expansion: ' + (d.stop ? 'stop, ' + d.stop : 'go on');
        }
        case EV.SEARCH_END: return 'search ends: ' + r.strings[r.a[i]];
        default: return name;
      }
    }

    updatePanel() {
      const r = this.r, f = this.fields, pos = this.state.pos;
      f.step.textContent = pos + ' of ' + r.n;
      f.event.textContent = this.describeEvent(pos - 1);
      f.time.textContent = fmt(this.time()) + ' s';
      const b = lastBelow(r.batch, pos);
      if (b >= 0) {
        const hood = Number.isNaN(r.z[b]) ? (r.b[b] > 0 ? 'k ' + r.b[b] : '') : (Number.isFinite(r.z[b]) ? 'radius ' + fmt(r.z[b]) : 'complete graph');
        f.batch.textContent = r.a[b] + ' (' + (this.addedInBatch.get(b) || 0) + ' vertices added; ' + hood + ')';
      } else {
        f.batch.textContent = '-';
      }
      let alive = 0;
      const s = this.state;
      for (let v = 0; v < s.alive.length; ++v) alive += s.alive[v];
      const prunedSoFar = lowerBound(r.pruned, pos);
      f.graph.textContent = alive + ' vertices (' + prunedSoFar + ' pruned so far)';
      const ss = lastBelow(r.searchStart, pos);
      const se = lastBelow(r.searchEnd, pos);
      f.search.textContent = ss < 0 ? '-' : ('from C0 = ' + fmt(r.x[ss]) + (se > ss ? ', ended: ' + r.strings[r.a[se]] : ', running'));
      const eF = lowerBound(r.expandF, pos), eB = lowerBound(r.expandB, pos);
      f.expansions.textContent = 'F ' + eF + ', B ' + eB + ' (of ' + r.expandF.length + ', ' + r.expandB.length + ')';
      f.edges.textContent = lowerBound(r.edge, pos) + ', invalid ' + lowerBound(r.invalid, pos);
      const inc = lastBelow(r.incumbent, pos);
      if (inc >= 0) {
        f.cost.textContent = fmt(r.x[inc]);
        f.costFull.textContent = String(r.x[inc]);
        f.incumbentStep.textContent = 'step ' + (inc + 1) + ', ' + fmt(r.y[inc]) + ' s, ' + r.a[inc] + ' vertices';
      } else {
        f.cost.textContent = 'none';
        f.costFull.textContent = 'none';
        f.incumbentStep.textContent = '-';
      }
      const m = lastBelow(r.meet, pos);
      f.meeting.textContent = m < 0 ? '-' : (SIDES[r.flags[m] & 1] + ' at ' + r.b[m] + ', cost ' + fmt(r.x[m]) + ', step ' + (m + 1));
      const cb = this.lastInSearch(r.checkBefore);
      f.tops.textContent = cb < 0 ? '-' : ('F ' + (r.a[cb] === NO_VERTEX ? 'empty' : r.a[cb] + ' (key ' + fmt(r.x[cb]) + ')') +
        ', B ' + (r.b[cb] === NO_VERTEX ? 'empty' : r.b[cb] + ' (key ' + fmt(r.y[cb]) + ')'));
      const c = this.lastInSearch(r.check);
      if (c < 0) {
        f.check.textContent = r.check.length > 0 ? '-' : 'none (this planner makes no termination checks of BTIT*\'s kind)';
        f.decision.textContent = '-';
        f.decision.className = 'v';
      } else {
        const d = checkDetails(r, c);
        const C = r.z[c];
        const parts = [(r.type[c] === EV.CHECK_BEFORE ? 'before' : 'after') + ' expanding on ' + SIDES[r.flags[c] & 1] + ', C = ' + fmt(C)];
        for (const [name, value] of d.values) {
          // A name ending in '?' is a flag that selects a condition (TerminationPolicy.h).
          parts.push(name.endsWith('?') ? name.slice(0, -1) + ': ' + (value ? 'yes' : 'no')
            : name + ' = ' + fmt(value) + (value >= C ? ' ≥ C' : ' < C'));
        }
        if (d.values.length === 0) parts.push('(the policy compared nothing)');
        f.check.textContent = parts.join('\n');
        f.decision.textContent = d.stop ? 'stop: ' + d.stop : 'go on';
        f.decision.className = d.stop ? 'v check-stop' : 'v';
      }
    }

    draw() {
      if (!this.dirty) return;
      this.dirty = false;
      const started = performance.now();
      for (const view of this.views) this.drawView(view);
      this.updatePanel();
      // The last 1000 frames' drawing times (ms), for measurements (tests/view/measure_page.py).
      if (this.drawTimes.length === 1000) this.drawTimes.shift();
      this.drawTimes.push(performance.now() - started);
    }

    drawView(view) {
      if (!view.scale || view.canvas.width !== Math.round((view.canvas.clientWidth || 400) * (window.devicePixelRatio || 1))) view.resize();
      const ctx = view.canvas.getContext('2d');
      const r = this.r, s = this.state, p = this.problem;
      const [ai, aj] = view.axes;
      const coord = [this.px, this.py, this.pz];
      const U = coord[ai], W = coord[aj];
      const px = view.ratio;
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.fillStyle = '#ffffff';
      ctx.fillRect(0, 0, view.canvas.width, view.canvas.height);
      ctx.lineJoin = 'round';
      // The world: bounds and obstacles.
      ctx.strokeStyle = '#000000';
      ctx.lineWidth = 1.5 * px;
      ctx.strokeRect(view.X(view.lo[0]), view.Y(view.hi[1]), (view.hi[0] - view.lo[0]) * view.scale, (view.hi[1] - view.lo[1]) * view.scale);
      ctx.globalAlpha = p.position_dimension === 3 ? 0.35 : 1;
      for (const outline of view.outlines) {
        if (outline.length < 3) continue;
        ctx.beginPath();
        ctx.moveTo(view.X(outline[0][0]), view.Y(outline[0][1]));
        for (let k = 1; k < outline.length; ++k) ctx.lineTo(view.X(outline[k][0]), view.Y(outline[k][1]));
        ctx.closePath();
        ctx.fillStyle = COLORS.obstacle;
        ctx.fill();
        ctx.strokeStyle = COLORS.obstacleEdge;
        ctx.lineWidth = 0.6 * px;
        ctx.stroke();
      }
      ctx.globalAlpha = 1;
      // Samples.
      let treeEdges = 0;
      for (let v = 0; v < s.alive.length; ++v) {
        if (s.parent[0][v] >= 0) ++treeEdges;
        if (s.parent[1][v] >= 0) ++treeEdges;
      }
      const large = treeEdges > LARGE_TREE || s.alive.length > 4 * LARGE_TREE;
      const dot = (large ? 1.2 : 2.2) * px;
      ctx.fillStyle = COLORS.sample;
      for (let v = 0; v < s.alive.length; ++v) {
        if (!s.alive[v]) continue;
        ctx.fillRect(view.X(U[v]) - dot / 2, view.Y(W[v]) - dot / 2, dot, dot);
      }
      // Invalid edges whose ends are still in the graph: those the current search found, or
      // (the pane's checkbox) every one found so far. The first batches' large radius makes
      // most checked edges invalid, so they are drawn light, under the trees.
      const invalid = lowerBound(r.invalid, s.pos);
      const first = this.allInvalid.checked ? 0 : lowerBound(r.invalid, lastBelow(r.searchStart, s.pos) + 1);
      ctx.strokeStyle = COLORS.invalid;
      ctx.lineWidth = (large ? 0.5 : 0.8) * px;
      ctx.globalAlpha = 0.45;
      ctx.beginPath();
      for (let k = first; k < invalid; ++k) {
        const i = r.invalid[k];
        const a = r.a[i], b = r.b[i];
        if (!s.alive[a] || !s.alive[b]) continue;
        ctx.moveTo(view.X(U[a]), view.Y(W[a]));
        ctx.lineTo(view.X(U[b]), view.Y(W[b]));
      }
      ctx.stroke();
      ctx.globalAlpha = 1;
      // Both trees.
      for (const side of [1, 0]) {
        const parent = s.parent[side];
        ctx.strokeStyle = side === 0 ? COLORS.forward : COLORS.backward;
        ctx.lineWidth = (large ? 0.7 : 1.4) * px;
        ctx.beginPath();
        for (let v = 0; v < parent.length; ++v) {
          const q = parent[v];
          if (q < 0 || !s.alive[v] || !s.alive[q]) continue;
          ctx.moveTo(view.X(U[q]), view.Y(W[q]));
          ctx.lineTo(view.X(U[v]), view.Y(W[v]));
        }
        ctx.stroke();
      }
      // The incumbent: its steered trajectory when the recording has it.
      const inc = lastBelow(r.incumbent, s.pos);
      if (inc >= 0) {
        const ordinal = lowerBound(r.incumbent, inc);
        const trajectory = this.trajectories[ordinal];
        let points;
        if (trajectory && trajectory.positions && trajectory.positions.length > 1) {
          points = trajectory.positions.map((q) => [q[ai], q[aj]]);
        } else {
          points = incumbentPath(r, inc).map((v) => [U[v], W[v]]);
        }
        ctx.strokeStyle = COLORS.incumbent;
        ctx.lineWidth = 2.6 * px;
        ctx.beginPath();
        ctx.moveTo(view.X(points[0][0]), view.Y(points[0][1]));
        for (let k = 1; k < points.length; ++k) ctx.lineTo(view.X(points[k][0]), view.Y(points[k][1]));
        ctx.stroke();
      }
      // Start and goal.
      const disc = (x, color) => {
        const radius = Math.max(p.robot_radius * view.scale, 3 * px);
        ctx.beginPath();
        ctx.arc(view.X(x[ai]), view.Y(x[aj]), radius, 0, 2 * Math.PI);
        ctx.fillStyle = color;
        ctx.globalAlpha = 0.85;
        ctx.fill();
        ctx.globalAlpha = 1;
        ctx.strokeStyle = '#000';
        ctx.lineWidth = 0.8 * px;
        ctx.stroke();
      };
      disc(p.start, COLORS.start);
      disc(p.goal, COLORS.goal);
      // Queue tops, the last expansion and the last meeting of the current search.
      const ring = (v, color, radius) => {
        if (v === NO_VERTEX || v >= s.alive.length) return;
        ctx.beginPath();
        ctx.arc(view.X(U[v]), view.Y(W[v]), radius * px, 0, 2 * Math.PI);
        ctx.strokeStyle = color;
        ctx.lineWidth = 2 * px;
        ctx.stroke();
      };
      const cb = this.lastInSearch(r.checkBefore);
      if (cb >= 0) {
        ring(r.a[cb], COLORS.forward, 6);
        ring(r.b[cb], COLORS.backward, 6);
      }
      const e = Math.max(this.lastInSearch(r.expandF), this.lastInSearch(r.expandB));
      if (e >= 0) ring(r.a[e], COLORS.expanded, 4);
      const m = this.lastInSearch(r.meet);
      if (m >= 0) ring(r.b[m], COLORS.meeting, 8);
    }
  }

  const panes = [];
  let activePane = null;
  let drawPending = false;
  function scheduleDraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      for (const pane of panes) pane.draw();
    });
  }

  document.addEventListener('keydown', (event) => {
    const pane = activePane || panes[0];
    if (!pane || event.target.tagName === 'SELECT') return;
    const actions = {
      ArrowRight: () => pane.stepExpansion(1), ArrowLeft: () => pane.stepExpansion(-1),
      PageDown: () => pane.stepBatch(1), PageUp: () => pane.stepBatch(-1),
      ' ': () => pane.toggle(),
    };
    if (actions[event.key]) {
      event.preventDefault();
      if (event.key !== ' ') pane.stop();
      actions[event.key]();
      pane.changed();
    }
  });
  window.addEventListener('resize', () => {
    for (const pane of panes) { for (const v of pane.views) v.scale = 0; pane.dirty = true; }
    scheduleDraw();
  });

  // What tests and other scripts may read: the panes and whether the page is ready.
  window.btitView = { ready: false, panes, error: null, loadSeconds: null };

  // Where the page opens (for links and screenshots): #step=N, #incumbent=K (each pane's K-th
  // incumbent, 1 the first, or its last), #first-meeting, #end; joined with '&'. Each pane is
  // moved; without a hash the page opens at step 0.
  function startAt(hash) {
    for (const part of hash.replace(/^#/, '').split('&')) {
      const [key, value] = part.split('=');
      for (const pane of panes) {
        const r = pane.r;
        if (key === 'step') pane.seek(Number(value));
        if (key === 'end') pane.seek(r.n);
        if (key === 'first-meeting') pane.seek(pane.firstMeetingStep);
        if (key === 'incumbent' && r.incumbent.length > 0) {
          const k = Math.max(1, Math.min(r.incumbent.length, Number(value) || 1));
          pane.seek(pane.incumbentStep(r.incumbent[k - 1]));
        }
        if (key === 'all-invalid') pane.allInvalid.checked = true;
      }
    }
  }

  async function load() {
    const started = performance.now();
    window.btitView.scriptStarted = started / 1000;
    const status = document.getElementById('status');
    const container = document.getElementById('panes');
    const blocks = document.querySelectorAll('script[type="application/x-btit-recording"]');
    try {
      let index = 0;
      const phases = window.btitView.phases = { base64: 0, gunzip: 0, parse: 0, prepare: 0 };
      for (const block of blocks) {
        let t = performance.now();
        const lap = (phase) => { const now = performance.now(); phases[phase] += (now - t) / 1000; t = now; };
        const bytes = base64Bytes(block.textContent);
        lap('base64');
        const buffer = await gunzip(bytes);
        lap('gunzip');
        const recording = parseRecording(buffer, block.dataset.name || ('recording ' + index));
        lap('parse');
        panes.push(new Pane(index, recording, container));
        lap('prepare');
        ++index;
      }
      startAt(location.hash);
      for (const pane of panes) pane.draw();
      window.btitView.loadSeconds = (performance.now() - started) / 1000;
      status.textContent = panes.length + ' recording' + (panes.length === 1 ? '' : 's') + ', decoded in ' + fmt(window.btitView.loadSeconds) + ' s';
      window.btitView.ready = true;
    } catch (error) {
      window.btitView.error = String(error);
      status.textContent = 'error: ' + error.message;
      status.className = 'error';
      console.error(error);
    }
  }
  load();
})();
