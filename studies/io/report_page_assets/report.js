// The report page's script (studies/io/report_page.hpp, docs/report-page.md).
//
// It draws every view from the JSON block #clutchopt-data that clutchopt wrote into the page:
// the study's summary.json verbatim and the CSV tables of the folder as their cells; it
// computes nothing the run did not write (no statistic, no fit), only picks, sorts and draws.
// Hand-written SVG and one canvas view (the DOE scatter matrix) instead of a charting
// library: the views need scatter, line, band, bar and heat-map charts with hover, a shared
// time cursor and a brushed selection, which fit in this one file (about 80 kB) inlined into
// every page, where a vendored library (ECharts 6.1.0's dist/echarts.min.js: 1.1 MB) would
// be copied into each of the ~20 shipped folders; and every drawn point is a DOM element (or
// a counted canvas mark) that the browser test checks against the embedded rows.
(function () {
  'use strict';

  const DATA = JSON.parse(document.getElementById('clutchopt-data').textContent);
  const SUMMARY = DATA.summary;
  const FILES = DATA.files.map(([path, bytes]) => ({ path, bytes }));
  const SVGNS = 'http://www.w3.org/2000/svg';
  const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#7f7f7f', '#bcbd22'];

  // ---------------------------------------------------------------- small helpers
  function h(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'text') e.textContent = v;
      else if (k === 'html') e.innerHTML = v;
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
      else e.setAttribute(k, v === true ? '' : v);
    }
    for (const c of children.flat(Infinity)) if (c !== null && c !== undefined && c !== false) e.append(c instanceof Node ? c : String(c));
    return e;
  }
  function svg(tag, attrs) {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {})) if (v !== undefined && v !== null) e.setAttribute(k, v);
    return e;
  }
  function num(v) {
    if (typeof v === 'number') return v;
    if (v === null || v === undefined || v === '' || typeof v === 'boolean') return NaN;
    const x = Number(v);
    return Number.isFinite(x) ? x : NaN;
  }
  const finite = Number.isFinite;
  // A number for axes and labels: 4 significant digits.
  function fmt(v, digits) {
    if (typeof v !== 'number') return v === null || v === undefined ? '' : String(v);
    if (!finite(v)) return String(v);
    if (v === 0) return '0';
    const a = Math.abs(v);
    if (Number.isInteger(v) && a < 1e7) return String(v);
    if (a >= 1e5 || a < 1e-3) return v.toExponential((digits || 4) - 1).replace(/\.?0+e/, 'e').replace('e+', 'e');
    return String(Number(v.toPrecision(digits || 4)));
  }
  // A number shown as a value (hover, tables): up to 10 significant digits, as written when shorter.
  function fmtValue(v) {
    if (typeof v !== 'number') return v === null || v === undefined ? '—' : String(v);
    const s = String(v);
    return s.length <= 12 ? s : String(Number(v.toPrecision(10)));
  }
  function bytes(n) {
    return n < 1024 ? n + ' B' : n < 1048576 ? (n / 1024).toFixed(1) + ' kB' : (n / 1048576).toFixed(1) + ' MB';
  }
  function seconds(s) {
    if (!finite(s)) return '';
    return s < 1 ? (s * 1000).toFixed(0) + ' ms' : s < 120 ? s.toFixed(2) + ' s' : (s / 60).toFixed(1) + ' min';
  }
  function slug(s) { return String(s).replace(/[^A-Za-z0-9_-]+/g, '-'); }
  function colour(k) { return PALETTE[k % PALETTE.length]; }
  // 20 distinguishable colours for categories (active sets): the palette, then its light tints.
  const CATEGORIES = PALETTE.concat(['#aec7e8', '#ff9896', '#98df8a', '#ffbb78', '#c5b0d5', '#c49c94', '#f7b6d2', '#9edae5', '#c7c7c7', '#dbdb8d']);
  function category(k) { return CATEGORIES[k % CATEGORIES.length]; }

  // ---------------------------------------------------------------- the tables
  class Table {
    constructor(path, t) {
      this.path = path;
      this.columns = t.columns;
      this.rows = t.rows;
      this.rowsInFile = t.rows_in_file;
      this.sampling = t.sampling || null;
      this.rowNumbers = t.row_numbers || null;
      this.index = new Map(this.columns.map((c, k) => [c, k]));
    }
    has(name) { return this.index.has(name); }
    col(name) { const k = this.index.get(name); return k === undefined ? [] : this.rows.map((r) => r[k]); }
    num(name) { return this.col(name).map(num); }
    get(r, name) { const k = this.index.get(name); return k === undefined ? undefined : this.rows[r][k]; }
    fileRow(r) { return this.rowNumbers ? this.rowNumbers[r] : r; }
    // The rows whose cell in `name` equals `value` (as text).
    where(name, value) {
      const k = this.index.get(name);
      const out = [];
      this.rows.forEach((row, r) => { if (String(row[k]) === String(value)) out.push(r); });
      return out;
    }
    distinct(name) { return [...new Set(this.col(name).map(String))]; }
  }
  const TABLES = new Map(Object.entries(DATA.tables).map(([p, t]) => [p, new Table(p, t)]));
  function table(path) { return TABLES.get(path) || null; }
  function fileExists(path) { return FILES.some((f) => f.path === path); }

  // The note beside a view drawn from a sampled table.
  function sampleNote(t) {
    if (!t || !t.sampling) return null;
    return h('div', { class: 'note', 'data-sampled': t.path },
      `${t.path}: ${t.rows.length} of its ${t.rowsInFile} rows drawn (${t.sampling}; the page keeps at most ` +
      `${DATA.limits.cells_per_table} cells a table, ${DATA.limits.cells_per_page} a page); the file has every row.`);
  }
  function missingNote(path, why) {
    return h('div', { class: 'note' }, `${path} is not in this folder${why ? ' (' + why + ')' : ''}: its view is left out.`);
  }

  // ---------------------------------------------------------------- tooltip and detail
  const tooltip = h('div', { id: 'tooltip' });
  function showTip(event, content) {
    tooltip.replaceChildren(content);
    tooltip.style.display = 'block';
    const pad = 14;
    let x = event.clientX + pad, y = event.clientY + pad;
    const w = tooltip.offsetWidth, hgt = tooltip.offsetHeight;
    if (x + w > window.innerWidth - 4) x = Math.max(4, event.clientX - w - pad);
    if (y + hgt > window.innerHeight - 4) y = Math.max(4, event.clientY - hgt - pad);
    tooltip.style.left = x + 'px';
    tooltip.style.top = y + 'px';
  }
  function hideTip() { tooltip.style.display = 'none'; }

  // Key-value rows as a small table; groups: [[heading, [[key, value, cls], ...]], ...].
  function kvTable(groups) {
    const body = [];
    for (const [heading, pairs] of groups) {
      if (!pairs.length) continue;
      if (heading) body.push(h('tr', {}, h('td', { class: 'group', colspan: 2, text: heading })));
      for (const [k, v, cls] of pairs)
        body.push(h('tr', {}, h('td', { text: k }), h('td', { class: (typeof v === 'number' ? 'num ' : '') + (cls || ''), 'data-key': k, text: fmtValue(v) })));
    }
    return h('table', {}, h('tbody', {}, body));
  }
  // A table row as groups of its columns: `groups` is [[heading, predicate(column)], ...]; the rest go last.
  function rowGroups(t, r, groups) {
    const used = new Set();
    const out = [];
    for (const [heading, test] of groups) {
      const pairs = [];
      for (const c of t.columns) if (!used.has(c) && test(c)) { used.add(c); pairs.push([c, t.get(r, c), marginClass(c, t.get(r, c))]); }
      out.push([heading, pairs]);
    }
    const rest = t.columns.filter((c) => !used.has(c)).map((c) => [c, t.get(r, c), '']);
    out.push([groups.length ? 'other' : '', rest]);
    return out;
  }
  function marginClass(column, value) {
    return /margin/.test(column) && !column.startsWith('moved.') && num(value) < 0 ? 'bad' : '';  // a negative margin: a limit violated
  }
  function rowTitle(t, r) {
    return `${t.path}, row ${t.fileRow(r) + 1} of ${t.rowsInFile}`;
  }
  function detailPanel() { return h('div', { class: 'detail', 'data-role': 'detail' }, h('span', { class: 'muted', text: 'Point at a mark to see its values; click to keep them here.' })); }
  function setDetail(panel, heading, content) { panel.replaceChildren(h('h4', { text: heading }), content); }

  // ---------------------------------------------------------------- scales
  function extent(values) {
    let lo = Infinity, hi = -Infinity;
    for (const v of values) if (finite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
    return lo <= hi ? [lo, hi] : [0, 1];
  }
  // Ticks at 1, 2, 2.5 or 5 times a power of ten inside [lo, hi], the range padded by `pad` of its width.
  function niceTicks(lo, hi, count, pad) {
    if (!(hi > lo)) { const d = Math.abs(lo) * 0.1 || 1; lo -= d; hi += d; }
    const p = (hi - lo) * (pad === undefined ? 0.04 : pad);
    lo -= p; hi += p;
    const raw = (hi - lo) / (count || 6);
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((st) => st >= raw * 0.999) || raw;
    const ticks = [];
    for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; ++k) ticks.push(Math.abs(k) < 1e-9 ? 0 : Number((k * step).toPrecision(12)));
    return { lo, hi, ticks };
  }
  function logTicks(lo, hi) {
    const ticks = [];
    for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); ++e) ticks.push(Math.pow(10, e));
    return { lo: ticks[0], hi: ticks[ticks.length - 1], ticks };
  }
  class Scale {
    constructor(values, a, b, opts) {
      opts = opts || {};
      this.log = !!opts.log;
      let [lo, hi] = extent(this.log ? values.filter((v) => v > 0) : values);
      if (opts.min !== undefined) lo = Math.min(lo, opts.min);
      if (opts.max !== undefined) hi = Math.max(hi, opts.max);
      if (opts.zero) { lo = Math.min(lo, 0); hi = Math.max(hi, 0); }
      const t = this.log ? logTicks(lo > 0 ? lo : 1e-3, hi > 0 ? hi : 1) : niceTicks(lo, hi, opts.ticks, opts.tight ? 0 : 0.04);
      this.lo = opts.tight && !this.log ? lo : t.lo;
      this.hi = opts.tight && !this.log ? hi : t.hi;
      if (!(this.hi > this.lo)) this.hi = this.lo + 1;
      this.ticks = t.ticks.filter((v) => v >= this.lo - 1e-12 * Math.abs(this.lo) && v <= this.hi + 1e-12 * Math.abs(this.hi));
      this.a = a; this.b = b;
    }
    px(v) {
      if (this.log) return this.a + (Math.log10(v) - Math.log10(this.lo)) / (Math.log10(this.hi) - Math.log10(this.lo)) * (this.b - this.a);
      return this.a + (v - this.lo) / (this.hi - this.lo) * (this.b - this.a);
    }
    value(p) {
      const f = (p - this.a) / (this.b - this.a);
      return this.log ? Math.pow(10, Math.log10(this.lo) + f * (Math.log10(this.hi) - Math.log10(this.lo))) : this.lo + f * (this.hi - this.lo);
    }
  }

  // ---------------------------------------------------------------- the x-y chart
  // Series are added, then render() builds the SVG. Point series are one <circle class="pt">
  // per drawn row (data-row = the row's index in the embedded table).
  class Chart {
    constructor(opts) {
      this.o = Object.assign({ width: 460, height: 300, left: 62, right: 14, top: 10, bottom: 42 }, opts);
      this.series = [];
      this.refs = [];
      this.legendItems = [];
    }
    points(xs, ys, o) { this.series.push(Object.assign({ type: 'points', xs, ys }, o)); return this; }
    line(xs, ys, o) { this.series.push(Object.assign({ type: 'line', xs, ys }, o)); return this; }
    band(xs, lo, hi, o) { this.series.push(Object.assign({ type: 'band', xs, lo, hi }, o)); return this; }
    bars(x0, x1, ys, o) { this.series.push(Object.assign({ type: 'bars', x0, x1, ys }, o)); return this; }
    markers(xs, ys, o) { this.series.push(Object.assign({ type: 'markers', xs, ys }, o)); return this; }
    vline(x, o) { if (finite(x)) this.refs.push(Object.assign({ axis: 'x', v: x }, o)); return this; }
    hline(y, o) { if (finite(y)) this.refs.push(Object.assign({ axis: 'y', v: y }, o)); return this; }
    legend(label, color, dash) { this.legendItems.push([label, color, dash]); return this; }
    render() {
      const o = this.o;
      const W = o.width, H = o.height;
      const allX = [], allY = [];
      for (const s of this.series) {
        if (s.type === 'bars') { allX.push(...s.x0, ...s.x1); allY.push(...s.ys, 0); continue; }
        allX.push(...s.xs);
        if (s.type === 'band') allY.push(...s.lo, ...s.hi); else allY.push(...s.ys);
      }
      for (const r of this.refs) if (r.inRange !== false) (r.axis === 'x' ? allX : allY).push(r.v);
      const xs = new Scale(allX, o.left, W - o.right, { log: o.xLog, min: o.xMin, max: o.xMax, zero: o.xZero, tight: o.xTight });
      const ys = new Scale(allY, H - o.bottom, o.top, { log: o.yLog, min: o.yMin, max: o.yMax, zero: o.yZero });
      this.xs = xs; this.ys = ys;
      const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}` });
      const grid = svg('g', { class: 'grid' }), axis = svg('g', { class: 'axis' });
      for (const t of xs.ticks) {
        const p = xs.px(t);
        grid.append(svg('line', { x1: p, x2: p, y1: o.top, y2: H - o.bottom }));
        axis.append(svg('line', { x1: p, x2: p, y1: H - o.bottom, y2: H - o.bottom + 4 }));
        const label = svg('text', { x: p, y: H - o.bottom + 15, 'text-anchor': 'middle' }); label.textContent = fmt(t); axis.append(label);
      }
      for (const t of ys.ticks) {
        const p = ys.px(t);
        grid.append(svg('line', { x1: o.left, x2: W - o.right, y1: p, y2: p }));
        axis.append(svg('line', { x1: o.left - 4, x2: o.left, y1: p, y2: p }));
        const label = svg('text', { x: o.left - 6, y: p + 4, 'text-anchor': 'end' }); label.textContent = fmt(t); axis.append(label);
      }
      axis.append(svg('path', { d: `M${o.left},${o.top}V${H - o.bottom}H${W - o.right}`, fill: 'none' }));
      if (o.xLabel) { const t = svg('text', { x: (o.left + W - o.right) / 2, y: H - 6, 'text-anchor': 'middle' }); t.textContent = o.xLabel; axis.append(t); }
      if (o.yLabel) { const t = svg('text', { x: 12, y: (o.top + H - o.bottom) / 2, 'text-anchor': 'middle', transform: `rotate(-90 12 ${(o.top + H - o.bottom) / 2})` }); t.textContent = o.yLabel; axis.append(t); }
      root.append(grid, axis);
      const clipId = 'clip' + Math.random().toString(36).slice(2);
      const defs = svg('defs'); const clip = svg('clipPath', { id: clipId });
      clip.append(svg('rect', { x: o.left, y: o.top, width: W - o.left - o.right, height: H - o.top - o.bottom }));
      defs.append(clip); root.append(defs);
      const plot = svg('g', { 'clip-path': `url(#${clipId})` });
      root.append(plot);
      const X = (v) => xs.px(v), Y = (v) => ys.px(v);
      const ok = (x, y) => finite(x) && finite(y) && (!o.xLog || x > 0) && (!o.yLog || y > 0);
      for (const r of this.refs) {
        const line = r.axis === 'x' ? svg('line', { x1: X(r.v), x2: X(r.v), y1: o.top, y2: H - o.bottom }) : svg('line', { x1: o.left, x2: W - o.right, y1: Y(r.v), y2: Y(r.v) });
        line.setAttribute('stroke', r.color || '#555');
        line.setAttribute('stroke-dasharray', r.dash || '5 3');
        line.setAttribute('class', 'ref');
        plot.append(line);
        if (r.label) {
          const right = r.axis === 'x' && X(r.v) > (o.left + W - o.right) / 2;
          const t = r.axis === 'x' ? svg('text', { x: X(r.v) + (right ? -3 : 3), y: o.top + 11 + 12 * (r.row || 0), 'text-anchor': right ? 'end' : 'start' }) : svg('text', { x: W - o.right - 3, y: Y(r.v) - 3, 'text-anchor': 'end' });
          t.textContent = r.label; t.setAttribute('fill', r.color || '#555'); plot.append(t);
        }
      }
      for (const s of this.series) {
        const color = s.color || '#1f77b4';
        if (s.type === 'band') {
          let d = '';
          const idx = s.xs.map((x, k) => k).filter((k) => ok(s.xs[k], s.lo[k]) && ok(s.xs[k], s.hi[k]));
          idx.forEach((k, n) => { d += (n ? 'L' : 'M') + X(s.xs[k]).toFixed(2) + ',' + Y(s.hi[k]).toFixed(2); });
          idx.slice().reverse().forEach((k) => { d += 'L' + X(s.xs[k]).toFixed(2) + ',' + Y(s.lo[k]).toFixed(2); });
          if (d) plot.append(svg('path', { d: d + 'Z', fill: color, 'fill-opacity': s.opacity || 0.18, stroke: 'none', class: 'band' }));
        } else if (s.type === 'line') {
          let d = '', pen = false;
          for (let k = 0; k < s.xs.length; ++k) {
            if (!ok(s.xs[k], s.ys[k])) { pen = false; continue; }
            d += (pen ? 'L' : 'M') + X(s.xs[k]).toFixed(2) + ',' + Y(s.ys[k]).toFixed(2);
            pen = true;
          }
          if (d) plot.append(svg('path', { d, fill: 'none', stroke: color, 'stroke-width': s.width || 1.6, 'stroke-dasharray': s.dash, class: 'line', 'data-label': s.label }));
        } else if (s.type === 'bars') {
          const g = svg('g', { class: 'bars', 'data-label': s.label });
          for (let k = 0; k < s.ys.length; ++k) {
            if (!finite(s.ys[k]) || !finite(s.x0[k]) || !finite(s.x1[k])) continue;
            const y0 = Y(0), y1 = Y(s.ys[k]);
            const rect = svg('rect', { x: X(s.x0[k]), width: Math.max(0.5, X(s.x1[k]) - X(s.x0[k])), y: Math.min(y0, y1), height: Math.abs(y0 - y1), fill: color, 'fill-opacity': 0.75, class: 'bar', 'data-row': s.rows ? s.rows[k] : k });
            g.append(rect);
          }
          if (s.hover) hoverDelegate(g, '.bar', s.hover, s.click);
          plot.append(g);
        } else if (s.type === 'points' || s.type === 'markers') {
          const g = svg('g', { class: s.type === 'points' ? 'points' : 'markers', 'data-label': s.label, 'data-table': s.table });
          let drawn = 0;
          for (let k = 0; k < s.xs.length; ++k) {
            if (!ok(s.xs[k], s.ys[k])) continue;
            const c = typeof s.colors === 'function' ? s.colors(k) : color;
            const cls = s.type === 'points' ? 'pt' : 'pt marker';
            const row = s.rows ? s.rows[k] : k;
            let e;
            const x = X(s.xs[k]), y = Y(s.ys[k]);
            const shape = typeof s.shape === 'function' ? s.shape(k) : s.shape;
            const r = s.r || (s.type === 'markers' ? 6 : 3.2);
            if (shape === 'square') e = svg('rect', { x: x - r, y: y - r, width: 2 * r, height: 2 * r });
            else if (shape === 'diamond') e = svg('path', { d: `M${x},${y - r * 1.3}L${x + r * 1.3},${y}L${x},${y + r * 1.3}L${x - r * 1.3},${y}Z` });
            else if (shape === 'triangle') e = svg('path', { d: `M${x},${y - r * 1.3}L${x + r * 1.2},${y + r}L${x - r * 1.2},${y + r}Z` });
            else e = svg('circle', { cx: x.toFixed(2), cy: y.toFixed(2), r });
            e.setAttribute('fill', c);
            e.setAttribute('fill-opacity', s.opacity || (s.type === 'markers' ? 1 : 0.8));
            if (s.type === 'markers') { e.setAttribute('stroke', '#000'); e.setAttribute('stroke-width', '1'); }
            e.setAttribute('class', cls);
            e.setAttribute('data-row', row);
            g.append(e);
            ++drawn;
            if (s.labels) {
              const right = x > (o.left + W - o.right) * 0.75;
              const t = svg('text', { x: right ? x - r - 2 : x + r + 2, y: y - r - 1, 'text-anchor': right ? 'end' : 'start' }); t.textContent = s.labels[k]; g.append(t);
            }
          }
          g.setAttribute('data-drawn', drawn);
          if (s.hover) hoverDelegate(g, '.pt', s.hover, s.click);
          plot.append(g);
        }
      }
      if (o.cursor) o.cursor.attach(this, root, plot);
      const box = h('div', { class: 'chart', 'data-chart': o.id || '' });
      if (o.title) box.append(h('div', { class: 'title', text: o.title }));
      if (this.legendItems.length) box.append(h('div', { class: 'legend', style: `max-width:${W}px` }, this.legendItems.map(([label, c, dash]) => h('span', {}, h('i', { style: `background:${c};${dash ? 'height:2px;border-top:2px dashed ' + c + ';background:none' : ''}` }), label))));
      box.append(root);
      return box;
    }
  }
  // Hover and click on the marks of a group: handlers get (event, data-row).
  function hoverDelegate(group, selector, hover, click) {
    group.addEventListener('mouseover', (e) => {
      const mark = e.target.closest(selector);
      if (mark) hover(e, Number(mark.getAttribute('data-row')), mark);
    });
    group.addEventListener('mousemove', (e) => { if (e.target.closest(selector)) moveTip(e); });
    group.addEventListener('mouseout', (e) => { if (e.target.closest(selector)) hideTip(); });
    if (click) group.addEventListener('click', (e) => {
      const mark = e.target.closest(selector);
      if (mark) click(e, Number(mark.getAttribute('data-row')), mark);
    });
  }
  function moveTip(e) {
    if (tooltip.style.display !== 'block') return;
    showTip(e, tooltip.firstChild);
  }

  // ---------------------------------------------------------------- a shared time cursor
  // Charts of one group share their x axis: pointing at one draws the cursor in every chart
  // and lists every series' value at that x in the group's readout.
  class Cursor {
    constructor(readout) { this.charts = []; this.readout = readout; this.sources = []; }
    // A series whose value at the cursor is listed: xs must increase.
    source(label, xs, ys, unit) { this.sources.push({ label, xs, ys, unit }); }
    attach(chart, root, plot) {
      const o = chart.o;
      const line = svg('line', { y1: o.top, y2: o.height - o.bottom, stroke: '#000', 'stroke-width': 1, class: 'cursor', visibility: 'hidden' });
      plot.append(line);
      const overlay = svg('rect', { x: o.left, y: o.top, width: o.width - o.left - o.right, height: o.height - o.top - o.bottom, fill: 'transparent', class: 'cursor-area' });
      root.append(overlay);
      this.charts.push({ chart, line });
      overlay.addEventListener('mousemove', (e) => {
        const box = root.getBoundingClientRect();
        const x = chart.xs.value((e.clientX - box.left) * (o.width / box.width));
        this.set(x);
      });
    }
    set(x) {
      for (const { chart, line } of this.charts) {
        const p = chart.xs.px(x);
        line.setAttribute('x1', p); line.setAttribute('x2', p); line.setAttribute('visibility', 'visible');
      }
      const rows = [];
      for (const s of this.sources) {
        const k = nearestIndex(s.xs, x);
        if (k < 0) continue;
        rows.push([s.label, s.ys[k]]);
      }
      const t = this.sources.length ? this.sources[0].xs[nearestIndex(this.sources[0].xs, x)] : x;
      this.readout.replaceChildren(h('h4', { text: `at ${this.xName || 'x'} = ${fmtValue(t)}` }), kvTable([['', rows]]));
      this.readout.setAttribute('data-x', t);
    }
  }
  function nearestIndex(xs, x) {
    let lo = 0, hi = xs.length - 1;
    if (hi < 0) return -1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (xs[mid] < x) lo = mid; else hi = mid; }
    return Math.abs(xs[lo] - x) <= Math.abs(xs[hi] - x) ? lo : hi;
  }

  // ---------------------------------------------------------------- heat map
  // One <rect class="cell"> per drawn row of a grid table; colour by value (or category).
  function heatMap(o) {
    const W = o.width || 600, H = o.height || 420, left = 74, right = o.colorOf ? 14 : 96, top = 10, bottom = 44;
    // Log axes are drawn in log10 of the value.
    const tx = o.xLog ? (v) => (v > 0 ? Math.log10(v) : NaN) : (v) => v, ty = o.yLog ? (v) => (v > 0 ? Math.log10(v) : NaN) : (v) => v;
    const xv = o.xs.map(tx), yv = o.ys.map(ty);
    const ux = [...new Set(xv.filter(finite))].sort((a, b) => a - b);
    const uy = [...new Set(yv.filter(finite))].sort((a, b) => a - b);
    const ix = new Map(ux.map((v, k) => [v, k])), iy = new Map(uy.map((v, k) => [v, k]));
    const edges = (u) => {  // cell edges half-way between values
      if (u.length === 1) return [u[0] - 0.5, u[0] + 0.5];
      const e = [u[0] - (u[1] - u[0]) / 2];
      for (let k = 1; k < u.length; ++k) e.push((u[k - 1] + u[k]) / 2);
      e.push(u[u.length - 1] + (u[u.length - 1] - u[u.length - 2]) / 2);
      return e;
    };
    const ex = edges(ux), ey = edges(uy);
    const xs = new Scale(ex, left, W - right, { tight: true }), ys = new Scale(ey, H - bottom, top, { tight: true });
    xs.lo = ex[0]; xs.hi = ex[ex.length - 1]; ys.lo = ey[0]; ys.hi = ey[ey.length - 1];
    const ticksOf = (sc, log) => (log ? Array.from({ length: Math.floor(sc.hi) - Math.ceil(sc.lo) + 1 }, (_, k) => Math.ceil(sc.lo) + k) : niceTicks(sc.lo, sc.hi, 6, 0).ticks).filter((t) => t >= sc.lo && t <= sc.hi);
    const label = (t, log) => fmt(log ? Math.pow(10, t) : t);
    const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}` });
    const axis = svg('g', { class: 'axis' });
    for (const t of ticksOf(xs, o.xLog)) {
      const e = svg('text', { x: xs.px(t), y: H - bottom + 15, 'text-anchor': 'middle' }); e.textContent = label(t, o.xLog); axis.append(e);
      axis.append(svg('line', { x1: xs.px(t), x2: xs.px(t), y1: H - bottom, y2: H - bottom + 4 }));
    }
    for (const t of ticksOf(ys, o.yLog)) {
      const e = svg('text', { x: left - 6, y: ys.px(t) + 4, 'text-anchor': 'end' }); e.textContent = label(t, o.yLog); axis.append(e);
      axis.append(svg('line', { x1: left - 4, x2: left, y1: ys.px(t), y2: ys.px(t) }));
    }
    const xl = svg('text', { x: (left + W - right) / 2, y: H - 6, 'text-anchor': 'middle' }); xl.textContent = o.xLabel + (o.xLog ? ' (log)' : ''); axis.append(xl);
    const yl = svg('text', { x: 12, y: (top + H - bottom) / 2, 'text-anchor': 'middle', transform: `rotate(-90 12 ${(top + H - bottom) / 2})` }); yl.textContent = o.yLabel + (o.yLog ? ' (log)' : ''); axis.append(yl);
    const cells = svg('g', { class: 'cells', 'shape-rendering': 'crispEdges' });
    const values = o.values;
    const [vlo, vhi] = extent(values);
    const colorOf = o.colorOf || ((v) => finite(v) ? viridis((v - vlo) / ((vhi - vlo) || 1)) : '#ddd');
    let drawn = 0;
    for (let r = 0; r < xv.length; ++r) {
      if (!ix.has(xv[r]) || !iy.has(yv[r])) continue;
      const i = ix.get(xv[r]), j = iy.get(yv[r]);
      const x0 = xs.px(ex[i]), x1 = xs.px(ex[i + 1]), y0 = ys.px(ey[j + 1]), y1 = ys.px(ey[j]);
      cells.append(svg('rect', { x: x0.toFixed(2), y: y0.toFixed(2), width: (x1 - x0 + 0.6).toFixed(2), height: (y1 - y0 + 0.6).toFixed(2), fill: colorOf(values[r], r), class: 'cell', 'data-row': r }));
      ++drawn;
    }
    cells.setAttribute('data-drawn', drawn);
    root.append(cells, axis);
    if (o.marks) for (const m of o.marks) {
      const mx = tx(m.x), my = ty(m.y);
      if (!finite(mx) || !finite(my)) continue;
      const g = svg('g', { class: 'mark' });
      const cx = xs.px(mx), cy = ys.px(my);
      g.append(svg('circle', { cx, cy, r: 5, fill: 'none', stroke: '#fff', 'stroke-width': 2.5 }));
      g.append(svg('circle', { cx, cy, r: 5, fill: 'none', stroke: '#000', 'stroke-width': 1.2 }));
      const rightHalf = cx > (left + W - right) / 2;
      const t = svg('text', { x: cx + (rightHalf ? -8 : 8), y: cy + (cy < top + 12 ? 14 : cy > H - bottom - 8 ? -6 : 4), 'text-anchor': rightHalf ? 'end' : 'start' }); t.textContent = m.label; t.setAttribute('style', 'paint-order:stroke;stroke:#fff;stroke-width:3px');
      g.append(t); root.append(g);
    }
    // the colour bar (continuous values)
    if (!o.colorOf) {
      const bar = svg('g', {});
      const bx = W - right + 16, n = 40;
      for (let k = 0; k < n; ++k) bar.append(svg('rect', { x: bx, y: top + (H - top - bottom) * (1 - (k + 1) / n), width: 14, height: (H - top - bottom) / n + 0.5, fill: viridis(k / (n - 1)) }));
      for (const t of niceTicks(vlo, vhi, 5).ticks.filter((t) => t >= vlo && t <= vhi)) {
        const y = top + (H - top - bottom) * (1 - (t - vlo) / ((vhi - vlo) || 1));
        const label = svg('text', { x: bx + 18, y: y + 4 }); label.textContent = fmt(t); bar.append(label);
      }
      root.append(bar);
    }
    if (o.hover) hoverDelegate(cells, '.cell', o.hover, o.click);
    const box = h('div', { class: 'chart', 'data-chart': o.id || '' });
    if (o.title) box.append(h('div', { class: 'title', text: o.title }));
    if (o.legend) box.append(h('div', { class: 'legend', style: `max-width:${W}px` }, o.legend));
    box.append(root);
    return box;
  }
  // Viridis, 9 stops interpolated.
  const VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141], [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
  function viridis(f) {
    f = Math.max(0, Math.min(1, f)) * (VIRIDIS.length - 1);
    const k = Math.min(VIRIDIS.length - 2, Math.floor(f)), u = f - k;
    const c = VIRIDIS[k].map((a, i) => Math.round(a + (VIRIDIS[k + 1][i] - a) * u));
    return `rgb(${c[0]},${c[1]},${c[2]})`;
  }

  // ---------------------------------------------------------------- horizontal bars with intervals
  // items: [{label, values: [{v, lo, hi, color, name}], row}]; one <rect class="bar"> per value.
  function barChart(o) {
    const items = o.items;
    const groups = items.length ? items[0].values.length : 1;
    const rowH = Math.max(14, 8 * groups + 6), left = o.left || 190, right = 20, top = 8, bottom = 36;
    const W = o.width || 520, H = top + bottom + rowH * items.length;
    const all = [];
    for (const it of items) for (const v of it.values) all.push(v.v, v.lo, v.hi);
    const xs = new Scale(all, left, W - right, { zero: true, min: o.xMin, max: o.xMax });
    const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}` });
    const grid = svg('g', { class: 'grid' }), axis = svg('g', { class: 'axis' });
    for (const t of xs.ticks) {
      grid.append(svg('line', { x1: xs.px(t), x2: xs.px(t), y1: top, y2: H - bottom }));
      const label = svg('text', { x: xs.px(t), y: H - bottom + 14, 'text-anchor': 'middle' }); label.textContent = fmt(t); axis.append(label);
    }
    const xl = svg('text', { x: (left + W - right) / 2, y: H - 6, 'text-anchor': 'middle' }); xl.textContent = o.xLabel || ''; axis.append(xl);
    axis.append(svg('line', { x1: xs.px(0), x2: xs.px(0), y1: top, y2: H - bottom }));
    root.append(grid, axis);
    const bars = svg('g', { class: 'bars' });
    items.forEach((it, k) => {
      const y = top + k * rowH;
      const label = svg('text', { x: left - 6, y: y + rowH / 2 + 4, 'text-anchor': 'end' }); label.textContent = it.label; axis.append(label);
      const bh = (rowH - 6) / it.values.length;
      it.values.forEach((v, g) => {
        if (!finite(v.v)) return;
        const x0 = xs.px(Math.min(0, v.v)), x1 = xs.px(Math.max(0, v.v));
        const by = y + 3 + g * bh;
        bars.append(svg('rect', { x: x0, y: by, width: Math.max(0.8, x1 - x0), height: bh - 1, fill: v.color || colour(g), 'fill-opacity': 0.8, class: 'bar', 'data-row': it.row === undefined ? k : it.row, 'data-value': g }));
        if (finite(v.lo) && finite(v.hi)) {
          const cy = by + (bh - 1) / 2;
          bars.append(svg('path', { d: `M${xs.px(v.lo)},${cy}H${xs.px(v.hi)}M${xs.px(v.lo)},${cy - 3}V${cy + 3}M${xs.px(v.hi)},${cy - 3}V${cy + 3}`, stroke: '#000', 'stroke-width': 1, fill: 'none', class: 'interval' }));
        }
      });
    });
    bars.setAttribute('data-drawn', bars.querySelectorAll('.bar').length);
    root.append(bars);
    if (o.hover) hoverDelegate(bars, '.bar', o.hover, o.click);
    const box = h('div', { class: 'chart', 'data-chart': o.id || '' });
    if (o.title) box.append(h('div', { class: 'title', text: o.title }));
    if (o.legend) box.append(h('div', { class: 'legend' }, o.legend.map(([label, c]) => h('span', {}, h('i', { style: `background:${c}` }), label))));
    box.append(root);
    return box;
  }

  // ---------------------------------------------------------------- data tables
  function dataTable(columns, rows, o) {
    o = o || {};
    const head = h('tr', {}, columns.map((c) => h('th', { text: c.label || c })));
    const body = rows.map((row, r) => h('tr', { class: o.rowClass ? o.rowClass(row, r) : null, 'data-row': r },
      columns.map((c, k) => {
        const v = c.get ? c.get(row, r) : row[k];
        if (v instanceof Node) return h('td', {}, v);
        return h('td', { class: typeof v === 'number' ? 'num' : (c.cls ? c.cls(v, row) : null), text: fmtValue(v) });
      })));
    return h('div', { class: 'scroll' }, h('table', { class: 'data', 'data-table': o.id }, h('thead', {}, head), h('tbody', {}, body)));
  }
  // A CSV table as it is (the first `limit` rows, the rest behind a button).
  function csvTable(t, limit) {
    limit = limit || 60;
    const cols = t.columns.map((c) => ({ label: c }));
    const wrap = h('div', {});
    const draw = (n) => wrap.replaceChildren(dataTable(cols, t.rows.slice(0, n), { id: t.path }),
      n < t.rows.length ? h('button', { onclick: () => draw(t.rows.length), text: `show all ${t.rows.length} rows` }) : '', sampleNote(t) || '');
    draw(limit);
    return wrap;
  }
  function objectTable(obj, prefix) {
    const pairs = [];
    const walk = (v, key) => {
      if (v && typeof v === 'object' && !Array.isArray(v)) { for (const [k, x] of Object.entries(v)) walk(x, key ? key + '.' + k : k); return; }
      if (Array.isArray(v)) { pairs.push([key, v.every((x) => typeof x !== 'object') ? v.join(', ') : JSON.stringify(v)]); return; }
      pairs.push([key, v]);
    };
    walk(obj, prefix || '');
    return kvTable([['', pairs]]);
  }

  // ---------------------------------------------------------------- section helpers
  function sectionFiles(folder) { return FILES.filter((f) => f.path.startsWith(folder + '/')); }
  function filesList(files) {
    return h('ul', { class: 'files' }, files.map((f) => h('li', {}, h('a', { href: encodeURI(f.path), text: f.path }), ' ', h('span', { class: 'muted', text: bytes(f.bytes) }))));
  }
  function images(folder) {
    return sectionFiles(folder).filter((f) => /\.png$/.test(f.path)).map((f) => h('a', { href: encodeURI(f.path) }, h('img', { class: 'plot', src: encodeURI(f.path), alt: f.path, loading: 'lazy' })));
  }
  function firstImage(folder) { const f = sectionFiles(folder).find((x) => /\.png$/.test(x.path)); return f ? f.path : null; }
  // Hover and pin for the rows of one table: a tooltip with `groups`, the detail panel on click.
  function rowHandlers(t, panel, groups, heading) {
    const content = (r) => kvTable(rowGroups(t, r, groups || []));
    // The tooltip stays small: the first values; the panel beside the chart has them all.
    const brief = (r) => {
      let left = 12;
      const cut = rowGroups(t, r, groups || []).map(([g, pairs]) => { const kept = pairs.slice(0, Math.max(0, left)); left -= kept.length; return [g, kept]; });
      return h('div', {}, kvTable(cut), panel && left <= 0 ? h('div', { class: 'muted', text: 'every value: in the panel beside the chart' }) : '');
    };
    return {
      hover: (e, r, mark) => {
        showTip(e, h('div', {}, h('b', { text: heading ? heading(r) : rowTitle(t, r) }), brief(r)));
        if (panel) setDetail(panel, (heading ? heading(r) + ' — ' : '') + rowTitle(t, r), content(r));
        if (panel) panel.setAttribute('data-row', r);
      },
      click: (e, r) => { if (panel) { setDetail(panel, rowTitle(t, r), content(r)); panel.setAttribute('data-row', r); } },
    };
  }
  function unitOf(column) {
    const m = /_(N|Nm|A|W|J|s|m|mm|rad|V|N_m|1|s2|ms|ohm|H)$/.exec(column);
    return m ? m[1] : '';
  }

  // ---------------------------------------------------------------- views by kind
  const VIEWS = {};

  VIEWS.surface = (s, box) => {
    const t = table(`${s.folder}/surface.csv`);
    if (!t) return box.append(missingNote(`${s.folder}/surface.csv`));
    const xc = t.columns[0], yc = t.columns[1], vc = t.columns[2];
    const panel = detailPanel();
    const hv = rowHandlers(t, panel, [], null);
    const marks = [];
    if (s.minimum) marks.push({ x: s.minimum[xc], y: s.minimum[yc], label: 'min ' + fmt(s.minimum[vc]) });
    if (s.maximum) marks.push({ x: s.maximum[xc], y: s.maximum[yc], label: 'max ' + fmt(s.maximum[vc]) });
    box.append(h('div', { class: 'row' }, heatMap({ id: 'surface', title: `${vc} over ${xc} and ${yc}`, xs: t.num(xc), ys: t.num(yc), values: t.num(vc), xLabel: xc, yLabel: yc, xLog: s.x && s.x.log, yLog: s.y && s.y.log, marks, hover: hv.hover, click: hv.click }), panel), sampleNote(t) || '');
    if (s.output_changes_sign) box.append(h('p', { class: 'muted', text: `${vc} changes sign over the surface.` }));
  };

  VIEWS.optimum_surface = (s, box) => {
    const t = table(`${s.folder}/cells.csv`);
    if (!t) return box.append(missingNote(`${s.folder}/cells.csv`));
    const sx = s.surface.x, sy = s.surface.y, oc = s.objective.column;
    const feasible = t.num('feasible_1');
    const values = t.num(oc).map((v, r) => (feasible[r] === 1 ? v : NaN));
    const panel = detailPanel();
    const groups = [['cell', (c) => ['case_id', 'i', 'j', sx.column, sy.column, 'status', 'feasible_1', oc].includes(c)],
      ['active set', (c) => c === 'active_set' || c === 'active_set_label'],
      ['variables', (c) => (s.surface.variables || []).some((v) => c.startsWith(v.parameter + '_'))],
      ['margins per constraint', (c) => /\.margin_/.test(c)], ['active constraints (1 = active)', (c) => /\.active_1$/.test(c)], ['at a bound', (c) => /\.at_bound$/.test(c)]];
    const hv = rowHandlers(t, panel, groups, (r) => `${t.get(r, 'status')}, active set ${t.get(r, 'active_set_label') || '—'}`);
    const marks = [];
    for (const [key, label] of [['best_feasible', 'best'], ['worst_feasible', 'worst']]) if (s[key]) marks.push({ x: s[key][sx.column], y: s[key][sy.column], label });
    const objMap = heatMap({ id: 'optimum', width: 500, height: 400, title: `${s.objective.name} [${s.objective.unit}] (grey: no feasible design)`, xs: t.num(sx.column), ys: t.num(sy.column), values, xLabel: `${sx.axis} [${sx.unit}]`, yLabel: `${sy.axis} [${sy.unit}]`, marks, hover: hv.hover, click: hv.click });
    const labels = t.col('active_set_label').map((v) => (v === null ? '' : String(v)));
    const distinctLabels = [...new Set(labels)].sort();
    const catColour = (r) => (labels[r] ? category(distinctLabels.indexOf(labels[r])) : '#ddd');
    const legend = distinctLabels.filter((l) => l).map((l) => {
      const set = (s.active_sets || []).find((a) => a.label === l);
      return h('span', { title: set ? set.active.join(', ') : '' }, h('span', { class: 'swatch', style: `background:${category(distinctLabels.indexOf(l))}` }), l);
    });
    const setMap = heatMap({ id: 'active-sets', width: 420, height: 400, title: 'active set of each cell (labels: the list below)', xs: t.num(sx.column), ys: t.num(sy.column), values: labels, colorOf: (v, r) => catColour(r), xLabel: `${sx.axis} [${sx.unit}]`, yLabel: `${sy.axis} [${sy.unit}]`, legend, hover: hv.hover, click: hv.click });
    box.append(h('div', { class: 'row' }, objMap, setMap, panel), sampleNote(t) || '');
    if (s.active_sets) box.append(h('details', {}, h('summary', { text: `the ${s.active_sets.length} active sets` }),
      dataTable(['label', 'cells', 'active constraints and bounds'], s.active_sets.map((a) => [a.label, a.cells, a.active.join(', ')]))));
    if (s.counts) box.append(objectTable({ counts: s.counts }));
  };

  VIEWS.pareto = (s, box) => {
    const t = table(`${s.folder}/front.csv`);
    if (!t) return box.append(missingNote(`${s.folder}/front.csv`));
    const [o1, o2] = s.objectives.map((o) => o.quantity);
    const panel = detailPanel();
    const methods = t.distinct('method');
    const groups = [['method', (c) => ['method', 'case_id', 'knee', 'polish', 'polish_case_id'].includes(c)], ['objectives', (c) => c === o1 || c === o2],
      ['margins per constraint group', (c) => c.startsWith('margin.')], ['active set', (c) => c === 'active'], ['moved by the polish', (c) => c.startsWith('moved.')],
      ['variables', (c) => /^[a-z_]+\.[a-z_]+_/.test(c)]];
    const hv = rowHandlers(t, panel, groups, (r) => `${t.get(r, 'method')} case ${t.get(r, 'case_id')}${num(t.get(r, 'knee')) === 1 ? ' (knee)' : ''}`);
    const method = t.col('method').map(String);
    const chart = new Chart({ id: 'front', width: 620, height: 420, xLabel: `${o1} (${s.objectives[0].sense})`, yLabel: `${o2} (${s.objectives[1].sense})`, title: 'best-known front: point at a design' });
    methods.forEach((m, k) => {
      const f = table(`${s.folder}/front_${m}.csv`);
      if (f) {
        const order = f.rows.map((_, r) => r).sort((a, b) => num(f.get(a, o1)) - num(f.get(b, o1)));
        chart.line(order.map((r) => num(f.get(r, o1))), order.map((r) => num(f.get(r, o2))), { color: colour(k), width: 1, dash: '3 3' });
      }
      chart.legend(`${m} (${t.where('method', m).length} points on the best-known front; dashed: its own front)`, colour(k));
    });
    chart.points(t.num(o1), t.num(o2), { table: t.path, colors: (r) => colour(methods.indexOf(method[r])), hover: hv.hover, click: hv.click, r: 3.4 });
    const m = table(`${s.folder}/markers.csv`);
    if (m) {
      const shapes = { paper_design: 'square', knee: 'diamond' };
      const mh = (e, r) => showTip(e, h('div', {}, h('b', { text: String(m.get(r, 'label')) }), kvTable([['', m.columns.map((c) => [c, m.get(r, c)])]]), markerDesign(s, String(m.get(r, 'marker')))));
      chart.markers(m.num(o1), m.num(o2), { shape: (r) => shapes[m.get(r, 'marker')] || 'triangle', colors: (r) => (m.get(r, 'marker') === 'paper_design' ? '#ffd400' : m.get(r, 'marker') === 'knee' ? '#fff' : '#ccc'), labels: m.col('label').map(String), hover: mh,
        click: (e, r) => setDetail(panel, String(m.get(r, 'label')), h('div', {}, kvTable([['', m.columns.map((c) => [c, m.get(r, c)])]]), markerDesign(s, String(m.get(r, 'marker'))))) });
    }
    box.append(h('div', { class: 'row' }, chart.render(), panel), sampleNote(t) || '');
    const rows = Object.entries(s.methods || {}).map(([name, v]) => [name, v.front_points, v.cases, v.model_evaluations, v.hypervolume, v.hypervolume_ratio_to_best_known, v.evaluation_time_s]);
    box.append(h('h3', { text: 'methods' }), dataTable(['method', 'front points', 'cases', 'model evaluations', 'hypervolume', 'ratio to best known', 'evaluation time [s]'], rows));
    if (s.best_known_front && s.best_known_front.knee) box.append(h('p', {}, h('b', { text: 'knee: ' }), `${s.best_known_front.knee.method} case ${s.best_known_front.knee.case_id}, active: ${s.best_known_front.knee.active || '—'}`));
  };
  function markerDesign(s, marker) {
    let d = null;
    if (marker === 'paper_design' && s.paper_design) d = s.paper_design.design;
    if (marker === 'knee' && s.best_known_front && s.best_known_front.knee) d = s.best_known_front.knee.design;
    const m = /^optimum_of_(.*)$/.exec(marker);
    if (m) for (const method of Object.values(s.methods || {})) for (const o of method.single_objective_optima || []) if (o.optimum_of === m[1]) d = o.design;
    return d ? h('div', {}, h('div', { class: 'group', text: 'design' }), objectTable(d)) : '';
  }

  VIEWS.montecarlo = (s, box) => {
    const stats = table(`${s.folder}/statistics.csv`), hist = table(`${s.folder}/histograms.csv`), cdf = table(`${s.folder}/cdf.csv`), limits = table(`${s.folder}/limits.csv`);
    if (limits) {
      box.append(h('h3', { text: 'limits: failure probability with its 95 % interval' }));
      box.append(dataTable(['limit', 'output', 'min', 'max', 'violations', 'cases', 'probability', 'Clopper-Pearson interval', 'Wilson interval'],
        limits.rows.map((_, r) => [limits.get(r, 'limit'), limits.get(r, 'output'), limits.get(r, 'min'), limits.get(r, 'max'), limits.get(r, 'violations'), limits.get(r, 'cases'), limits.get(r, 'probability_1'),
          `${fmtValue(limits.get(r, 'clopper_pearson_lower_1'))} – ${fmtValue(limits.get(r, 'clopper_pearson_upper_1'))}`, `${fmtValue(limits.get(r, 'wilson_lower_1'))} – ${fmtValue(limits.get(r, 'wilson_upper_1'))}`]),
        { id: 'limits', rowClass: (row) => (num(row[4]) > 0 ? 'active' : null) }));
    }
    if (!stats) return;
    const outputs = stats.col('output').map(String);
    const grid = h('div', { class: 'row' });
    outputs.forEach((out, k) => {
      const panel = h('div', { class: 'detail', 'data-role': 'detail' });
      const lims = limits ? limits.where('output', out) : [];
      const nominal = s.nominal ? s.nominal[out] : NaN;
      const refs = (chart) => {
        lims.forEach((r, n) => {
          for (const side of ['min', 'max']) {
            const v = num(limits.get(r, side));
            if (finite(v)) chart.vline(v, { color: '#b3261e', label: `${limits.get(r, 'limit')} (P ${fmt(num(limits.get(r, 'probability_1')), 3)})`, row: n });
          }
        });
        if (finite(nominal)) chart.vline(nominal, { color: '#333', dash: '2 2', label: 'nominal', row: lims.length });
      };
      const cell = h('div', {});
      if (hist) {
        const rows = hist.where('output', out);
        const c = new Chart({ id: `hist-${k}`, width: 400, height: 240, title: `${out}: histogram`, xLabel: out, yLabel: 'cases' });
        refs(c);
        c.bars(rows.map((r) => num(hist.get(r, 'bin_from'))), rows.map((r) => num(hist.get(r, 'bin_to'))), rows.map((r) => num(hist.get(r, 'count'))), { color: colour(k), rows,
          hover: (e, r) => showTip(e, kvTable([['', hist.columns.map((col) => [col, hist.get(r, col)])]])) });
        cell.append(c.render(), sampleNote(hist) || '');
      }
      if (cdf) {
        const rows = cdf.where('output', out);
        const c = new Chart({ id: `cdf-${k}`, width: 400, height: 240, title: `${out}: empirical CDF`, xLabel: out, yLabel: 'P(value ≤ x)', yMin: 0, yMax: 1 });
        refs(c);
        const xs = rows.map((r) => num(cdf.get(r, 'value'))), ps = rows.map((r) => num(cdf.get(r, 'cumulative_probability_1')));
        c.line(xs, ps, { color: colour(k) });
        c.points(xs, ps, { table: cdf.path, rows, r: 1.6, color: colour(k), hover: (e, r) => showTip(e, kvTable([['', [['value', cdf.get(r, 'value')], ['cumulative probability', cdf.get(r, 'cumulative_probability_1')]]]])) });
        cell.append(c.render(), sampleNote(cdf) || '');
      }
      const sr = k;
      panel.append(h('h4', { text: out }), kvTable([['', stats.columns.filter((c) => c !== 'output').map((c) => [c, stats.get(sr, c)])]]));
      grid.append(h('div', { class: 'row', style: 'border-top:1px solid #eee;padding-top:6px' }, cell, panel));
    });
    box.append(h('h3', { text: 'the outputs' }), grid);
    const conv = table(`${s.folder}/convergence.csv`);
    if (conv) {
      const row = h('div', { class: 'row' });
      outputs.forEach((out, k) => {
        if (!conv.has(out + '.mean')) return;
        const c = new Chart({ id: `conv-${k}`, width: 340, height: 200, title: `${out}: mean with its interval`, xLabel: 'samples', yLabel: out, xLog: true, left: 70 });
        const xs = conv.num('samples');
        c.band(xs, conv.num(out + '.mean_lower'), conv.num(out + '.mean_upper'), { color: colour(k) });
        c.line(xs, conv.num(out + '.mean'), { color: colour(k) });
        c.points(xs, conv.num(out + '.mean'), { table: conv.path, color: colour(k), r: 2.5, hover: (e, r) => showTip(e, kvTable([['', conv.columns.filter((col) => col === 'samples' || col.startsWith(out + '.')).map((col) => [col, conv.get(r, col)])]])) });
        row.append(c.render());
      });
      box.append(h('details', {}, h('summary', { text: 'convergence of the means' }), row));
    }
  };

  VIEWS.sensitivity = (s, box) => {
    const tor = table(`${s.folder}/tornado.csv`), sob = table(`${s.folder}/indices.csv`), mor = table(`${s.folder}/morris.csv`);
    const row = h('div', { class: 'row' });
    if (tor) {
      for (const out of tor.distinct('output')) {
        const rows = tor.where('output', out).sort((a, b) => Math.abs(num(tor.get(b, 'elasticity_1'))) - Math.abs(num(tor.get(a, 'elasticity_1'))));
        row.append(barChart({ id: `tornado-${slug(out)}`, title: `${out}: local elasticities`, xLabel: 'elasticity (d ln output / d ln factor)',
          items: rows.map((r) => ({ label: String(tor.get(r, 'factor')), row: r, values: [{ v: num(tor.get(r, 'elasticity_1')) }] })),
          hover: (e, r) => showTip(e, kvTable([['', tor.columns.map((c) => [c, tor.get(r, c)])]])) }));
      }
    }
    if (sob) {
      for (const out of sob.distinct('output')) {
        const rows = sob.where('output', out).sort((a, b) => num(sob.get(b, 'total_1')) - num(sob.get(a, 'total_1')));
        row.append(barChart({ id: `sobol-${slug(out)}`, title: `${out}: Sobol indices with 95 % intervals`, xLabel: 'share of the variance', legend: [['first order', colour(0)], ['total', colour(1)]],
          items: rows.map((r) => ({ label: String(sob.get(r, 'factor')), row: r, values: [
            { v: num(sob.get(r, 'first_order_1')), lo: num(sob.get(r, 'first_order_lower_1')), hi: num(sob.get(r, 'first_order_upper_1')), color: colour(0) },
            { v: num(sob.get(r, 'total_1')), lo: num(sob.get(r, 'total_lower_1')), hi: num(sob.get(r, 'total_upper_1')), color: colour(1) }] })),
          hover: (e, r) => showTip(e, kvTable([['', sob.columns.map((c) => [c, sob.get(r, c)])]])) }));
      }
    }
    if (mor) {
      for (const out of mor.distinct('output')) {
        const rows = mor.where('output', out);
        const c = new Chart({ id: `morris-${slug(out)}`, width: 440, height: 300, title: `${out}: Morris screening`, xLabel: 'μ* (mean |elementary effect|)', yLabel: 'σ (spread of the effects)', xZero: true, yZero: true });
        c.points(rows.map((r) => num(mor.get(r, 'mu_star'))), rows.map((r) => num(mor.get(r, 'sigma'))), { table: mor.path, rows, r: 4,
          labels: rows.map((r) => (num(mor.get(r, 'mu_star')) > 0 ? String(mor.get(r, 'factor')) : '')),
          hover: (e, r) => showTip(e, kvTable([['', mor.columns.map((col) => [col, mor.get(r, col)])]])) });
        row.append(c.render());
      }
    }
    box.append(row);
  };

  VIEWS.doe = (s, box) => {
    const t = table(`${s.folder}/cases.csv`);
    const me = table(`${s.folder}/main_effects.csv`);
    const factors = (s.design.factors || []).map((f) => f.column);
    const outputs = (s.design.outputs || []).map((o) => o.name).filter((o) => !t || t.has(o));
    if (me) {
      const row = h('div', { class: 'row' });
      outputs.forEach((out, k) => {
        const c = new Chart({ id: `main-${slug(out)}`, width: 360, height: 230, title: `${out}: main effects`, xLabel: 'position of the factor in its range', yLabel: `mean ${out}`, left: 66 });
        factors.forEach((f, fk) => {
          const col = `${out}.mean_by.${f}`;
          if (!me.has(col)) return;
          const xs = me.num(`${f}.fraction_1`), ys = me.num(col);
          c.line(xs, ys, { color: colour(fk) });
          c.points(xs, ys, { table: me.path, color: colour(fk), r: 2.4, hover: (e, r) => showTip(e, kvTable([['', [['factor', f], ['bin', me.get(r, 'bin')], [f, me.get(r, f)], ['cases in the bin', me.get(r, `${f}.cases_1`)], [col, me.get(r, col)]]]])) });
        });
        row.append(c.render());
      });
      const legend = h('div', { class: 'legend' }, factors.map((f, fk) => h('span', {}, h('i', { style: `background:${colour(fk)}` }), f)));
      box.append(h('h3', { text: 'main effects: the mean of each output over the bins of each factor' }), legend, row, sampleNote(me) || '');
    }
    if (!t) return box.append(missingNote(`${s.folder}/cases.csv`));
    box.append(h('h3', { text: 'scatter matrix: drag a rectangle in a panel to select cases; they are highlighted in every panel' }));
    box.append(scatterMatrix(t, factors, outputs, s));
  };

  // Canvas panels (factors across, outputs down); hover shows a case, a drag selects cases.
  function scatterMatrix(t, xcols, ycols, s) {
    const W = 150, H = 120;
    const selection = new Set();
    let hovered = -1;
    const panels = [];
    const feasibleOf = (r) => String(t.get(r, 'status')) !== 'failed';
    const info = h('div', { class: 'detail', 'data-role': 'selection' }, h('span', { class: 'muted', text: 'Drag in a panel to select cases.' }));
    const hoverPanel = detailPanel();
    const grid = h('div', { class: 'matrix', style: `grid-template-columns: 18px repeat(${xcols.length}, ${W}px)` });
    const xsOf = new Map(xcols.map((c) => [c, t.num(c)])), ysOf = new Map(ycols.map((c) => [c, t.num(c)]));
    const scale = (vals, a, b) => { const [lo, hi] = extent(vals); const d = hi - lo || 1; return (v) => a + (v - lo) / d * (b - a); };
    for (const yc of ycols) {
      grid.append(h('div', { class: 'ylabel', title: yc, text: yc.length > 18 ? yc.slice(0, 17) + '…' : yc }));
      for (const xc of xcols) {
        const canvas = h('canvas', { width: W, height: H, 'data-x': xc, 'data-y': yc });
        const xv = xsOf.get(xc), yv = ysOf.get(yc);
        const px = scale(xv, 4, W - 4), py = scale(yv, H - 4, 4);
        const p = { canvas, xc, yc, xv, yv, px: xv.map(px), py: yv.map(py) };
        panels.push(p);
        canvas.pointAt = (r) => [p.px[r], p.py[r]];  // where row r is drawn (CSS pixels from the top left), for tests
        grid.append(canvas);
        let drag = null;
        canvas.addEventListener('mousedown', (e) => { const b = canvas.getBoundingClientRect(); drag = { x0: e.clientX - b.left, y0: e.clientY - b.top }; });
        canvas.addEventListener('mousemove', (e) => {
          const b = canvas.getBoundingClientRect();
          const x = e.clientX - b.left, y = e.clientY - b.top;
          if (drag) { drag.x1 = x; drag.y1 = y; drawAll(p, drag); return; }
          let best = -1, bd = 36;
          for (let r = 0; r < p.px.length; ++r) {
            if (!finite(p.xv[r]) || !finite(p.yv[r])) continue;
            const d = (p.px[r] - x) ** 2 + (p.py[r] - y) ** 2;
            if (d < bd) { bd = d; best = r; }
          }
          if (best !== hovered) { hovered = best; drawAll(); }
          if (best >= 0) {
            const content = kvTable([['inputs', xcols.map((c) => [c, t.get(best, c)])], ['outputs', ycols.map((c) => [c, t.get(best, c)])], ['', [['case_id', t.get(best, 'case_id')], ['status', t.get(best, 'status')]]]]);
            showTip(e, h('div', {}, h('b', { text: `case ${t.get(best, 'case_id')}` }), content));
            setDetail(hoverPanel, `case ${t.get(best, 'case_id')} (${rowTitle(t, best)})`, kvTable([['inputs', xcols.map((c) => [c, t.get(best, c)])], ['outputs', ycols.map((c) => [c, t.get(best, c)])]]));
            hoverPanel.setAttribute('data-row', best);
          } else hideTip();
        });
        canvas.addEventListener('mouseleave', () => { hideTip(); if (hovered >= 0) { hovered = -1; drawAll(); } });
        window.addEventListener('mouseup', (e) => {
          if (!drag) return;
          const d = drag; drag = null;
          if (d.x1 === undefined || Math.abs(d.x1 - d.x0) < 3 || Math.abs(d.y1 - d.y0) < 3) { selection.clear(); }
          else {
            selection.clear();
            const [xa, xb] = [Math.min(d.x0, d.x1), Math.max(d.x0, d.x1)], [ya, yb] = [Math.min(d.y0, d.y1), Math.max(d.y0, d.y1)];
            for (let r = 0; r < p.px.length; ++r) if (finite(p.xv[r]) && finite(p.yv[r]) && p.px[r] >= xa && p.px[r] <= xb && p.py[r] >= ya && p.py[r] <= yb) selection.add(r);
          }
          drawBase(); drawAll(); showSelection(p);
        });
      }
    }
    grid.append(h('div', {}));
    for (const xc of xcols) grid.append(h('div', { class: 'label', title: xc, text: xc }));
    // Each panel's points are drawn into an off-screen canvas when the selection changes;
    // pointing and dragging only copy it back and draw the ring or the rectangle on top.
    function drawBase() {
      const any = selection.size > 0;
      for (const p of panels) {
        if (!p.base) { p.base = document.createElement('canvas'); p.base.width = W; p.base.height = H; }
        const g = p.base.getContext('2d');
        g.clearRect(0, 0, W, H);
        let drawn = 0, selected = 0;
        for (let r = 0; r < p.px.length; ++r) {
          if (!finite(p.xv[r]) || !finite(p.yv[r])) continue;
          ++drawn;
          if (any && selection.has(r)) { ++selected; continue; }
          g.fillStyle = any ? 'rgba(150,150,150,0.35)' : feasibleOf(r) ? 'rgba(31,119,180,0.45)' : 'rgba(214,39,40,0.8)';
          g.fillRect(p.px[r] - 1.2, p.py[r] - 1.2, 2.4, 2.4);
        }
        if (any) { g.fillStyle = 'rgba(255,127,14,0.95)'; for (const r of selection) if (finite(p.xv[r]) && finite(p.yv[r])) g.fillRect(p.px[r] - 1.6, p.py[r] - 1.6, 3.2, 3.2); }
        p.canvas.setAttribute('data-drawn', drawn);
        p.canvas.setAttribute('data-selected', selected);
      }
    }
    function drawAll(active, drag) {
      for (const p of panels) {
        if (drag && p !== active) continue;
        const g = p.canvas.getContext('2d');
        g.clearRect(0, 0, W, H);
        g.drawImage(p.base, 0, 0);
        if (hovered >= 0 && finite(p.xv[hovered]) && finite(p.yv[hovered])) { g.strokeStyle = '#000'; g.lineWidth = 1.5; g.beginPath(); g.arc(p.px[hovered], p.py[hovered], 4.5, 0, 2 * Math.PI); g.stroke(); }
        if (drag && drag.x1 !== undefined) { g.strokeStyle = '#000'; g.setLineDash([4, 3]); g.strokeRect(drag.x0, drag.y0, drag.x1 - drag.x0, drag.y1 - drag.y0); g.setLineDash([]); }
      }
    }
    function showSelection(p) {
      if (!selection.size) { info.replaceChildren(h('span', { class: 'muted', text: 'No case selected. Drag in a panel to select cases.' })); info.setAttribute('data-selected', 0); return; }
      const rows = [...selection].sort((a, b) => a - b);
      const cols = ['case_id', ...xcols, ...ycols];
      info.replaceChildren(h('h4', { text: `${rows.length} cases selected in ${p.xc} × ${p.yc}` }),
        dataTable(cols, rows.slice(0, 200).map((r) => cols.map((c) => t.get(r, c))), { id: 'selection' }),
        rows.length > 200 ? h('div', { class: 'muted', text: `the first 200 of ${rows.length} shown` }) : '');
      info.setAttribute('data-selected', rows.length);
    }
    drawBase();
    drawAll();
    const feasibleNote = h('div', { class: 'muted', text: 'blue: cases; red: failed cases (their empty outputs are not drawn); orange: the selected cases, grey: the others.' });
    return h('div', {}, sampleNote(t) || '', feasibleNote, h('div', { class: 'row' }, grid, h('div', { class: 'side' }, hoverPanel, info)));
  }

  VIEWS.fit = (s, box) => {
    const pts = table(`${s.folder}/points.csv`), curve = table(`${s.folder}/curve.csv`);
    if (!pts || !curve) return box.append(missingNote(`${s.folder}/points.csv`));
    const panel = detailPanel();
    const hv = rowHandlers(pts, panel, [], (r) => `data line ${pts.get(r, 'source_line')}`);
    const inFit = pts.num('in_fit');
    const c = new Chart({ id: 'fit', width: 560, height: 360, title: `${s.title || s.name}: data, fitted curve and its 95 % band`, xLabel: 'travel [mm]', yLabel: 'force [N]' });
    c.band(curve.num('travel_mm'), curve.num('band95_lower_N'), curve.num('band95_upper_N'), { color: '#d62728', opacity: 0.25 });
    c.line(curve.num('travel_mm'), curve.num('force_N'), { color: '#d62728' });
    c.points(pts.num('travel_mm'), pts.num('force_N'), { table: pts.path, colors: (r) => (inFit[r] === 1 ? '#1f77b4' : '#aaa'), hover: hv.hover, click: hv.click, r: 2.6 });
    c.legend('fitted points', '#1f77b4').legend('points not in the fit (other branch)', '#aaa').legend('fit and 95 % band', '#d62728');
    const res = new Chart({ id: 'residuals', width: 560, height: 200, title: 'residuals of the fitted points', xLabel: 'travel [mm]', yLabel: 'residual [N]' });
    res.hline(0, { color: '#333', dash: '1 0' });
    const rx = pts.num('travel_mm').map((x, r) => (inFit[r] === 1 ? x : NaN));
    res.points(rx, pts.num('residual_N'), { table: pts.path, color: '#1f77b4', r: 2.4, hover: hv.hover, click: hv.click });
    box.append(h('div', { class: 'row' }, h('div', { class: 'column' }, c.render(), res.render()), panel), sampleNote(pts) || '', sampleNote(curve) || '');
    const figures = [['status', s.status], ['form', s.form], ['free parameters', s.free_parameters], ['rmse [N]', s.rmse_N], ['R²', s.r_squared], ['AIC', s.aic], ['BIC', s.bic], ['points fitted', s.inputs && s.inputs.points_fitted], ['loss', s.inputs && s.inputs.loss]];
    box.append(kvTable([['', figures]]));
    const cmp = table(`${s.folder}/compare.csv`);
    if (cmp) box.append(h('h3', { text: 'model comparison' }), csvTable(cmp));
  };

  // Time series of one section: `runs` are [{label, table}]; each chart draws `column` of every run.
  function timeCharts(box, runs, columns, timeColumn, title) {
    const readout = h('div', { class: 'detail', 'data-role': 'cursor' }, h('span', { class: 'muted', text: 'Point at a chart: every chart shows the same time and this panel lists the values.' }));
    const cursor = new Cursor(readout);
    cursor.xName = timeColumn;
    const row = h('div', { class: 'row' });
    // A column that is one constant in every run (no disturbance, say) gets no chart.
    const varies = (col) => runs.some((run) => { const ys = run.table.num(col).filter(finite); return ys.some((y) => y !== ys[0]); });
    columns.filter(varies).forEach((col, k) => {
      const chart = new Chart({ id: `time-${slug(col)}`, width: 380, height: 210, title: col, xLabel: timeColumn, yLabel: col, cursor, left: 66 });
      runs.forEach((run, n) => {
        if (!run.table.has(col)) return;
        const ts = run.table.num(timeColumn), ys = run.table.num(col);
        chart.line(ts, ys, { color: colour(n), label: run.label });
        cursor.source(`${col} — ${run.label}`, ts, ys);
      });
      if (k === 0) runs.forEach((run, n) => chart.legend(run.label, colour(n)));
      row.append(chart.render());
    });
    box.append(title ? h('h3', { text: title }) : '', h('div', { class: 'timegrid' }, row, readout));
    for (const run of runs) { const n = sampleNote(run.table); if (n) box.append(n); }
  }

  VIEWS.simulation = (s, box) => {
    const runs = [];
    for (const v of s.variants || []) {
      const t = v.trajectory ? table(v.trajectory) : null;
      if (t) runs.push({ label: v.label, table: t });
      else if (v.trajectory) box.append(missingNote(v.trajectory, 'trajectories are regenerated by the command, not kept in git'));
    }
    if (runs.length) {
      const wanted = ['normal_force_N', 'motor_angle_rad', 'motor_current_A', 'current_A', 'piston_travel_mm', 'piston_travel_m', 'voltage_V', 'motor_speed_rad_per_s', 'electrical_power_W', 'disturbance_force_N'];
      const have = wanted.filter((c) => runs.some((r) => r.table.has(c)));
      const columns = have.length ? have : runs[0].table.columns.filter((c) => c !== 'time_s' && !c.startsWith('state.')).slice(0, 6);
      timeCharts(box, runs, columns, 'time_s', 'responses on a shared time axis');
    }
    const rows = [];
    for (const v of s.variants || []) for (const m of v.manoeuvres || []) rows.push([v.label, ...Object.values(m).map((x) => (typeof x === 'object' && x !== null ? JSON.stringify(x) : x))]);
    const first = (s.variants || []).flatMap((v) => v.manoeuvres || [])[0];
    if (first) box.append(h('h3', { text: 'manoeuvres' }), dataTable(['variant', ...Object.keys(first)], rows));
    box.append(dataTable(['variant', 'electrical energy [J]', 'energy balance residual [J]', 'integrator steps', 'wall time [s]'], (s.variants || []).map((v) => [v.label, v.electrical_energy_J, v.energy_balance_residual_J, v.integrator_steps, v.wall_time_s])));
  };

  VIEWS.upshift = (s, box) => {
    const t = table(`${s.folder}/upshift.csv`);
    if (t) {
      const pick = (re) => t.columns.filter((c) => re.test(c));
      const groups = [['motor currents', pick(/^motor_current/)], ['motor powers', pick(/^motor_power/)], ['normal forces', pick(/^normal_force/)], ['motor angles', pick(/^motor_angle_[12]/)], ['output torque', pick(/output_torque|^output_/)], ['speeds', pick(/speed/).slice(0, 4)]];
      const readout = h('div', { class: 'detail', 'data-role': 'cursor' }, h('span', { class: 'muted', text: 'Point at a chart: every chart shows the same time.' }));
      const cursor = new Cursor(readout); cursor.xName = 'time_s';
      const row = h('div', { class: 'row' });
      const ts = t.num('time_s');
      for (const [title, cols] of groups) {
        if (!cols.length) continue;
        const chart = new Chart({ id: `upshift-${slug(title)}`, width: 380, height: 230, title, xLabel: 'time_s', cursor, left: 66 });
        cols.slice(0, 6).forEach((c, k) => { const ys = t.num(c); chart.line(ts, ys, { color: colour(k) }); chart.legend(c, colour(k)); cursor.source(c, ts, ys); });
        row.append(chart.render());
      }
      box.append(h('div', { class: 'timegrid' }, row, readout), sampleNote(t) || '');
    } else box.append(missingNote(`${s.folder}/upshift.csv`));
    if (s.metrics) {
      const paper = s.paper || {};
      box.append(h('h3', { text: 'metrics, beside the paper' }), dataTable(['metric', 'model', 'paper'], Object.entries(s.metrics).map(([k, v]) => [k, v, paper[k] === undefined ? '' : paper[k]])));
    }
  };

  VIEWS.quasi_static = (s, box) => {
    box.append(h('div', { class: 'row' }, h('div', {}, h('h3', { text: 'outputs at the operating point' }), objectTable(s.outputs || {})),
      h('div', {}, h('h3', { text: 'over the travel' }), objectTable(s.over_travel || {}), h('h3', { text: 'operating point' }), objectTable(s.operating_point || {}))));
  };

  function optimizerViews(s, box, prefix) {
    const folder = s.folder;
    const vars = table(`${folder}/variables.csv`);
    if (vars) {
      const items = vars.rows.map((_, r) => {
        const lo = num(vars.get(r, 'lower')), hi = num(vars.get(r, 'upper'));
        const f = (v) => (num(v) - lo) / ((hi - lo) || 1);
        return { label: String(vars.get(r, 'variable')), row: r, values: [{ v: f(vars.get(r, 'start')), color: '#999' }, { v: f(vars.get(r, 'optimum')), color: colour(0) }] };
      });
      box.append(h('div', { class: 'row' }, barChart({ id: 'variables', title: 'variables: start and optimum within their bounds (0 = lower, 1 = upper)', xMin: 0, xMax: 1, items, legend: [['start', '#999'], ['optimum', colour(0)]],
        hover: (e, r) => showTip(e, kvTable([['', vars.columns.map((c) => [c, vars.get(r, c)])]])) }), dataTable(vars.columns, vars.rows, { id: vars.path })));
    }
    const histories = sectionFiles(folder).map((f) => [f.path, /\/history_([a-z0-9]+)\.csv$/.exec(f.path)]).filter(([, m]) => m).map(([path, m]) => [path, m[1]]);
    if (histories.length) {
      const objCol = (t) => t.columns.find((c) => c.startsWith('objective'));
      const c = new Chart({ id: 'convergence', width: 520, height: 260, title: 'convergence: objective at each evaluation (points) and the best feasible so far (line)', xLabel: 'evaluation', yLabel: 'objective' });
      histories.forEach((m, k) => {
        const t = table(m[0]);
        if (!t) return;
        const best = t.columns.find((col) => col.startsWith('best_feasible'));
        c.points(t.num('evaluation'), t.num(objCol(t)), { table: t.path, color: colour(k), r: 2, opacity: 0.5, hover: (e, r) => showTip(e, h('div', {}, h('b', { text: m[1] }), kvTable([['', t.columns.map((col) => [col, t.get(r, col)])]]))) });
        if (best) c.line(t.num('evaluation'), t.num(best), { color: colour(k) });
        c.legend(m[1], colour(k));
      });
      box.append(c.render());
    }
    const cons = table(`${folder}/constraints.csv`);
    if (cons) {
      const order = cons.rows.map((_, r) => r).sort((a, b) => num(cons.get(a, 'margin')) - num(cons.get(b, 'margin')));
      const shown = order.slice(0, 25);
      box.append(h('h3', { text: `constraints: the ${shown.length} with the least margin of ${cons.rows.length} (active ones shaded)` }),
        dataTable(cons.columns, shown.map((r) => cons.rows[r]), { id: cons.path, rowClass: (row) => (String(row[cons.index.get('active')]) === '1' || row[cons.index.get('active')] === true || String(row[cons.index.get('active')]) === 'true' ? 'active' : null) }), sampleNote(cons) || '');
    }
    const travel = table(`${folder}/travel.csv`);
    if (travel) {
      const designs = travel.distinct('design');
      const row = h('div', { class: 'row' });
      for (const col of ['motor_torque_engaging_Nm', 'fail_safe_margin_N', 'aiding_force_N', 'spring_force_N']) {
        if (!travel.has(col)) continue;
        const c = new Chart({ id: `travel-${col}`, width: 360, height: 220, title: `${col} over the travel`, xLabel: 'piston travel [mm]', yLabel: col, left: 66 });
        designs.forEach((d, k) => { const rows = travel.where('design', d); c.line(rows.map((r) => num(travel.get(r, 'piston_travel_mm'))), rows.map((r) => num(travel.get(r, col))), { color: colour(k) }); c.legend(d, colour(k)); });
        if (col === 'fail_safe_margin_N') c.hline(0, { color: '#b3261e' });
        row.append(c.render());
      }
      box.append(h('h3', { text: 'start design and optimum over the engagement travel' }), row);
    }
    const resp = table(`${folder}/response.csv`);
    if (resp) {
      const runs = [];
      for (const d of resp.distinct('design')) for (const sc of resp.distinct('scenario')) {
        const rows = resp.where('design', d).filter((r) => String(resp.get(r, 'scenario')) === sc);
        if (!rows.length) continue;
        runs.push({ label: `${d}, ${sc}`, table: subTable(resp, rows) });
      }
      const columns = resp.columns.filter((c) => !['design', 'scenario', 'time_s'].includes(c));
      timeCharts(box, runs, columns, 'time_s', 'responses of the start design and the optimum');
      const n = sampleNote(resp); if (n) box.append(n);
    }
    for (const name of ['scenarios', 'before_after', 'mechanism', 'comparison', 'calibration']) {
      const t = table(`${folder}/${name}.csv`);
      if (t) box.append(h('h3', { text: name.replace('_', ' ') }), csvTable(t, 50));
    }
  }
  function subTable(t, rows) {
    const sub = new Table(t.path, { columns: t.columns, rows: rows.map((r) => t.rows[r]), rows_in_file: t.rowsInFile });
    return sub;
  }
  VIEWS.optimize = (s, box) => {
    const figures = [['status', s.status], ['feasible', s.feasible], ['objective', s.objective], ['objective at the start', s.objective_at_start], ['beats the start', s.beats_start], ['solvers agree', s.solvers_agree]].filter(([, v]) => v !== undefined);
    box.append(kvTable([['', figures.map(([k, v]) => [k, typeof v === 'object' ? JSON.stringify(v) : v, k === 'feasible' && v === false ? 'bad' : ''])]]));
    optimizerViews(s, box);
  };
  VIEWS.robust = (s, box) => {
    const target = s.target || {};
    box.append(kvTable([['', [['feasible', s.feasible, s.feasible === false ? 'bad' : ''], ['failure probability aimed at (each limit)', target.failure_probability], ['confidence', target.confidence],
      ['limits', (target.limits || []).join(', ')], ['target met', target.met, target.met === false ? 'bad' : ''], ['price in peak [%]', s.price_in_peak_percent], ['formulation', s.formulation]]]]));
    // Fresh validation samples: the probability of violating each limit, with its 95 % interval, nominal beside robust.
    const fresh = [['nominal optimum', s.nominal_fresh], ['robust optimum', s.robust_fresh]].filter(([, v]) => v);
    if (fresh.length) {
      const names = [];
      for (const [, v] of fresh) for (const c of [v.probability_of_failure_any_limit, ...(v.by_constraint || [])]) if (c && !names.includes(c.name)) names.push(c.name);
      const find = (v, n) => [v.probability_of_failure_any_limit, ...(v.by_constraint || [])].find((c) => c && c.name === n);
      const cell = (c) => (c ? `${fmtValue(c.probability)} (${fmtValue(c.ci95_lower)} – ${fmtValue(c.ci95_upper)}), ${c.failures} of ${c.samples}` : '');
      box.append(h('h3', { text: 'fresh validation samples: probability of violating each limit, with its 95 % interval' }),
        dataTable(['limit', ...fresh.map(([label]) => label)], names.map((n) => [n, ...fresh.map(([, v]) => cell(find(v, n)))]), { id: 'validation' }));
      const items = names.map((n, k) => ({ label: n, row: k, values: fresh.map(([, v], g) => { const c = find(v, n) || {}; return { v: c.probability, lo: c.ci95_lower, hi: c.ci95_upper, color: g ? colour(0) : '#999' }; }) }));
      box.append(barChart({ id: 'validation-bars', title: 'probability of violating each limit (bars) and its 95 % interval', xLabel: 'probability', items, legend: fresh.map(([label], g) => [label, g ? colour(0) : '#999']),
        hover: (e, k) => showTip(e, kvTable([[names[k], fresh.map(([label, v]) => [label, cell(find(v, names[k]))])]])) }));
    }
    const val = table(`${s.folder}/validation.csv`);
    if (val) box.append(h('details', {}, h('summary', { text: 'validation samples (validation.csv)' }), csvTable(val, 20)));
    optimizerViews(s, box);
  };

  VIEWS.report = (s, box) => {
    const t = table(`${s.folder}/claims.csv`);
    if (!t) return box.append(missingNote(`${s.folder}/claims.csv`));
    const agree = t.col('agree').map(String);
    const n = agree.filter((a) => a === 'true').length;
    box.append(h('p', {}, h('b', { text: `${n} of ${t.rows.length} claims agree` }), ' with the model (Table 3 constants)', t.has('calibrated_agree') ? `; with the calibrated motor: ${t.col('calibrated_agree').map(String).filter((a) => a === 'true').length} of ${t.rows.length}.` : '.'));
    const source = (r) => String(t.get(r, 'model_source') || '').split('#')[0].split('/')[0];
    const verdict = (v) => h('span', { class: String(v) === 'true' ? 'good' : String(v) === 'false' ? 'bad' : 'muted', text: String(v) === 'true' ? 'agrees' : String(v) === 'false' ? 'differs' : String(v || '—') });
    const rows = t.rows.map((_, r) => r);
    const cols = [
      { label: 'claim', get: (row, k) => h('div', {}, h('div', { class: 'muted', text: String(t.get(k, 'group')) }), String(t.get(k, 'claim'))) },
      { label: 'paper', get: (row, k) => `${fmtValue(t.get(k, 'paper'))} ${t.get(k, 'unit') || ''}${t.get(k, 'paper_text') ? ' (' + t.get(k, 'paper_text') + ')' : ''}` },
      { label: 'model', get: (row, k) => `${fmtValue(num(t.get(k, 'model')))} ${t.get(k, 'unit') || ''}` },
      { label: 'tolerance', get: (row, k) => t.get(k, 'tolerance') },
      { label: 'verdict', get: (row, k) => verdict(t.get(k, 'agree')) },
      { label: 'calibrated model', get: (row, k) => (t.has('calibrated_model') ? fmtValue(num(t.get(k, 'calibrated_model'))) : '') },
      { label: 'calibrated', get: (row, k) => (t.has('calibrated_agree') ? verdict(t.get(k, 'calibrated_agree')) : '') },
      { label: 'why it differs', get: (row, k) => String(t.get(k, 'why') || '') },
      { label: 'source and plot', get: (row, k) => {
        const folder = source(k);
        const img = folder ? firstImage(folder) : null;
        return h('div', {}, folder ? h('a', { href: '#sec-' + slug(folder), text: folder }) : '', img ? h('div', {}, h('a', { href: encodeURI(img) }, h('img', { class: 'thumb', src: encodeURI(img), alt: img, loading: 'lazy' }))) : '');
      } },
    ];
    box.append(dataTable(cols, rows, { id: 'claims', rowClass: (row, r) => (agree[r] === 'false' ? 'active' : null) }));
  };

  // ---------------------------------------------------------------- the page
  function header() {
    const sections = SUMMARY.sections || [];
    const total = sections.reduce((a, s) => a + (finite(s.wall_time_s) ? s.wall_time_s : 0), 0);
    const status = DATA.exit_status;
    const reasons = [];
    if (SUMMARY.failed_cases > 0) reasons.push(`${SUMMARY.failed_cases} of ${SUMMARY.cases} cases failed (status 'failed' in cases.sqlite)`);
    for (const why of SUMMARY.requirements_not_met || []) reasons.push('not met: ' + why);
    const kv = [['study file', SUMMARY.study_file], ['clutchopt', SUMMARY.clutchopt_version], ['sections', sections.length], ['sections\u2019 time', seconds(total)]];
    if (SUMMARY.cases !== undefined) kv.push(['cases', `${SUMMARY.cases} (${SUMMARY.failed_cases} failed), in ${SUMMARY.case_database}`]);
    if (SUMMARY.command_line_settings) kv.push(['command-line settings', SUMMARY.command_line_settings.join('; ')]);
    return h('header', { class: 'study' },
      h('h1', { text: SUMMARY.name }),
      h('div', { text: SUMMARY.description || '' }),
      h('div', { style: 'margin:6px 0' }, h('span', { class: 'badge ' + (status === 0 ? 'good' : 'bad'), id: 'exit-status', text: `exit status ${status}` }), ' ', reasons.length ? h('span', { class: 'bad', text: reasons.join('; ') }) : h('span', { class: 'muted', text: 'every section delivered what it was asked for' })),
      h('div', { class: 'kv' }, kv.flatMap(([k, v]) => [h('div', { text: k }), h('div', { text: String(v) })])),
      h('div', { class: 'muted', style: 'font-size:12px' }, `Page written by ${DATA.generated_by} from this folder's summary.json and CSV files; every number on it is theirs. `, h('a', { href: 'summary.json', text: 'summary.json' })));
  }
  function parametersBlock() {
    const p = SUMMARY.parameters || {};
    const fields = Object.entries(p.fields || {});
    const changed = fields.filter(([, f]) => f.set_by !== 'default').length;
    const rows = fields.map(([name, f]) => [name, f.symbol || '', f.value, f.unit || '', f.set_by || '']);
    return h('details', { id: 'parameters' }, h('summary', { text: `parameters: ${fields.length} fields, ${changed} not at their default (set: ${p.parameter_set || '?'}, diaphragm ${p.diaphragm || '?'})` }),
      dataTable(['parameter', 'symbol', 'value', 'unit', 'set by'], rows, { id: 'parameters', rowClass: (row) => (row[4] !== 'default' ? 'active' : null) }));
  }
  function filesBlock() {
    const total = FILES.reduce((a, f) => a + f.bytes, 0);
    return h('details', { id: 'files' }, h('summary', { text: `every file of the folder: ${FILES.length} files, ${bytes(total)}` }), filesList(FILES));
  }
  function sectionBlock(s) {
    const box = h('section', { id: 'sec-' + slug(s.folder), 'data-kind': s.kind, 'data-folder': s.folder });
    const meta = [`[[${s.kind}]] ${s.folder}`, seconds(s.wall_time_s)];
    if (s.cases !== undefined) meta.push(`${s.cases} cases, ${s.failed_cases} failed`);
    box.append(h('h2', { text: s.title || s.name || s.folder }), h('div', { class: 'muted', text: meta.filter((x) => x).join(' · ') }));
    const unmet = (SUMMARY.requirements_not_met || []).filter((w) => w.startsWith(s.folder + ':'));
    for (const w of unmet) box.append(h('div', { class: 'bad', text: 'not met: ' + w }));
    const view = VIEWS[s.kind];
    const body = h('div', { class: 'view' });
    box.append(body);
    if (view) {
      try { view(s, body); } catch (error) { body.append(h('div', { class: 'bad view-error', text: `this view could not be drawn: ${error.message}` })); console.error(error); }
    } else body.append(h('p', { class: 'muted', text: `no interactive view for [[${s.kind}]] sections; its tables and plots are below.` }));
    const imgs = images(s.folder);
    if (imgs.length) box.append(h('details', {}, h('summary', { text: `the section's static plots (${imgs.length} PNG)` }), imgs));
    const tables = [...TABLES.values()].filter((t) => t.path.startsWith(s.folder + '/'));
    if (tables.length) {
      const holder = h('div', {});
      const select = h('select', { onchange: () => holder.replaceChildren(csvTable(TABLES.get(select.value))) }, h('option', { value: '', text: 'choose a table' }), tables.map((t) => h('option', { value: t.path, text: `${t.path} (${t.rowsInFile} rows)` })));
      box.append(h('details', {}, h('summary', { text: `the section's tables (${tables.length} CSV)` }), select, holder));
    }
    box.append(h('details', {}, h('summary', { text: 'the section\u2019s summary (as in summary.json)' }), objectTable(Object.fromEntries(Object.entries(s).filter(([k]) => k !== 'files')))));
    box.append(h('details', {}, h('summary', { text: `the section's files (${sectionFiles(s.folder).length})` }), filesList(sectionFiles(s.folder))));
    return box;
  }
  function build() {
    const app = document.getElementById('app');
    const sections = SUMMARY.sections || [];
    const toc = h('nav', { class: 'toc' }, sections.map((s) => h('div', {}, h('a', { href: '#sec-' + slug(s.folder), text: s.title || s.folder }), ' ', h('span', { class: 'muted', text: `[[${s.kind}]] ${seconds(s.wall_time_s)}` }))));
    const main = h('main', {}, toc, parametersBlock(), filesBlock());
    app.append(header(), main, tooltip);
    for (const s of sections) main.append(sectionBlock(s));
    document.body.setAttribute('data-ready', '1');
  }
  build();
})();
