// The HTML plan page's script (core/render/page/plan_page.h): reads the plan data embedded by
// plan_page.cc, draws the part with three.js (window.THREE, embedded before this script) and wires
// the controls that docs/USAGE.md describes. Plain browser JavaScript, no modules, no network.
'use strict';

(function () {
  const data = JSON.parse(document.getElementById('plan-data').textContent);

  // ---- binary buffers (base64, little-endian) ------------------------------------------------
  function bytes(b64) {
    const text = atob(b64 || '');
    const out = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
    return out;
  }
  function typed(Type, b64) {
    const b = bytes(b64);
    return new Type(b.buffer, 0, b.byteLength / Type.BYTES_PER_ELEMENT);
  }
  const positions = typed(Float32Array, data.positions_f32);
  const indices = typed(Uint32Array, data.indices_u32);
  const faceCount = indices.length / 3;
  const cadFace = data.cad_face_i32 ? typed(Int32Array, data.cad_face_i32) : null;
  const faceScallop = data.face_scallop_f32 ? typed(Float32Array, data.face_scallop_f32) : null;

  // Unit face normals (zero for degenerate faces) from the float32 positions.
  const normals = new Float32Array(3 * faceCount);
  for (let f = 0; f < faceCount; ++f) {
    const a = 3 * indices[3 * f], b = 3 * indices[3 * f + 1], c = 3 * indices[3 * f + 2];
    const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1], uz = positions[b + 2] - positions[a + 2];
    const vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1], vz = positions[c + 2] - positions[a + 2];
    let nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const len = Math.hypot(nx, ny, nz);
    if (len > 0) { nx /= len; ny /= len; nz /= len; }
    normals[3 * f] = nx; normals[3 * f + 1] = ny; normals[3 * f + 2] = nz;
  }

  // ---- the plans shown: the plan itself, then its alternatives when the data has them ----------
  // A plan view: {name, setups: [{direction, rotation_to_z, ...}], faceSetup: Int8Array | null,
  // unreachable: Uint32Array, summary}. An alternative without per-face setups shows its axes and
  // figures over the uncoloured part.
  function planView(name, src, fallbackSummary) {
    return {
      name: name,
      setups: src.setups || [],
      faceSetup: src.face_setup_i8 ? typed(Int8Array, src.face_setup_i8) : null,
      unreachable: typed(Uint32Array, src.unreachable_u32 || data.unreachable_u32),
      summary: src.summary || fallbackSummary || {},
    };
  }
  const plans = [planView('plan', data, data.summary)];
  // Each alternative: {setups: [{direction, rotation_to_z, nearest_axis, axis_angle_deg}],
  // summary: {coverage, served_quality, assigned_area}, is_plan}. The one that is the plan itself
  // shows the plan; the others their axes, views and figures over the part, whose faces keep only
  // what does not depend on the directions (unreachable, invalid).
  const alternativeView = [];
  (data.alternatives || []).forEach((alt, i) => {
    if (alt.is_plan) { alternativeView.push(0); return; }
    alternativeView.push(plans.length);
    plans.push(planView('alternative ' + (i + 1), alt, alt.summary));
  });
  const mainFaceSetup = plans[0].faceSetup;

  // ---- scene ---------------------------------------------------------------------------------
  const container = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf6f6f2, 1);
  container.appendChild(renderer.domElement);

  const diagonal = data.diagonal > 0 ? data.diagonal : 1;
  const scene = new THREE.Scene();
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.01 * diagonal, 10 * diagonal);
  const target = new THREE.Vector3(0, 0, 0);
  const cameraDistance = 3 * diagonal;
  // three.js divides light by pi in its Lambert BRDF: intensities x pi give a face turned to the
  // light exactly its palette colour.
  scene.add(new THREE.AmbientLight(0xffffff, 0.45 * Math.PI));
  const headlight = new THREE.DirectionalLight(0xffffff, 0.55 * Math.PI);
  headlight.position.set(0.3, 0.4, 1);  // in the camera's frame: from just above the viewer
  camera.add(headlight);
  scene.add(camera);

  function srgb(rgb) { return new THREE.Color().setRGB(rgb[0] / 255, rgb[1] / 255, rgb[2] / 255, THREE.SRGBColorSpace); }
  function css(rgb) { return 'rgb(' + rgb[0] + ',' + rgb[1] + ',' + rgb[2] + ')'; }

  // One mesh per face group (a setup, unassigned, unreachable, invalid), so a toggle hides a group
  // and a pick maps back to the face through `faces`.
  let groups = [];     // {key, label, color, faces: Uint32Array, mesh}
  let arrows = [];     // THREE.ArrowHelper per setup
  let current = 0;     // index into plans
  const hidden = {};   // group key -> true when toggled off (kept across plan switches)

  function groupMesh(faces, color) {
    const pos = new Float32Array(9 * faces.length);
    const nor = new Float32Array(9 * faces.length);
    for (let i = 0; i < faces.length; ++i) {
      const f = faces[i];
      for (let c = 0; c < 3; ++c) {
        const v = 3 * indices[3 * f + c];
        pos[9 * i + 3 * c] = positions[v];
        pos[9 * i + 3 * c + 1] = positions[v + 1];
        pos[9 * i + 3 * c + 2] = positions[v + 2];
        nor[9 * i + 3 * c] = normals[3 * f];
        nor[9 * i + 3 * c + 1] = normals[3 * f + 1];
        nor[9 * i + 3 * c + 2] = normals[3 * f + 2];
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geometry.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
    geometry.computeBoundingSphere();
    // Open meshes and inward faces stay visible from behind.
    const material = new THREE.MeshLambertMaterial({ color: srgb(color), side: THREE.DoubleSide });
    return new THREE.Mesh(geometry, material);
  }

  function faceStatus(plan, f) {
    if (plan.faceSetup) return plan.faceSetup[f];
    // An alternative without per-face setups: invalid and unreachable faces are the plan's.
    return mainFaceSetup[f] === -2 ? -2 : mainFaceSetup[f] === -1 ? -4 : -3;
  }

  function buildGroups(plan) {
    groups.filter(g => g.mesh).forEach(g => { scene.remove(g.mesh); g.mesh.geometry.dispose(); g.mesh.material.dispose(); });
    arrows.forEach(a => { scene.remove(a); a.userData.dispose(); });
    groups = []; arrows = [];
    const unreachable = new Uint8Array(faceCount);
    plan.unreachable.forEach(f => { if (f < faceCount) unreachable[f] = 1; });
    const lists = new Map();
    const push = (key, f) => { if (!lists.has(key)) lists.set(key, []); lists.get(key).push(f); };
    for (let f = 0; f < faceCount; ++f) {
      const s = faceStatus(plan, f);
      if (s >= 0) push('setup' + s, f);
      else if (s === -1 || s === -4) push(unreachable[f] ? 'unreachable' : s === -1 ? 'unassigned' : 'part', f);
      else if (s === -2) push('invalid', f);
      else push('part', f);
    }
    const colors = data.colors;
    const order = plan.setups.map((s, k) => ({ key: 'setup' + k, label: 'setup ' + (k + 1), color: colors.setups[k % colors.setups.length] }));
    order.push({ key: 'unassigned', label: 'unassigned', color: colors.unassigned });
    order.push({ key: 'unreachable', label: 'unreachable', color: colors.unreachable });
    order.push({ key: 'invalid', label: 'invalid', color: colors.invalid });
    order.push({ key: 'part', label: 'part', color: [200, 200, 200] });
    for (const o of order) {
      const faces = Uint32Array.from(lists.get(o.key) || []);
      const mesh = faces.length ? groupMesh(faces, o.color) : null;
      if (mesh) { mesh.visible = !hidden[o.key]; scene.add(mesh); }
      groups.push({ key: o.key, label: o.label, color: o.color, faces: faces, mesh: mesh });
    }
    plan.setups.forEach((s, k) => {
      const c = colors.setups[k % colors.setups.length];
      const arrow = axisArrow(s.direction, [0.6 * c[0], 0.6 * c[1], 0.6 * c[2]]);
      arrow.visible = !hidden.arrows;
      scene.add(arrow);
      arrows.push(arrow);
    });
  }

  // A solid arrow from the part's centre along a tool axis (part -> spindle), in the setup's
  // colour darkened as in the PNG.
  function axisArrow(direction, rgb) {
    const d = new THREE.Vector3(direction[0], direction[1], direction[2]).normalize();
    const length = 0.6 * diagonal, head = 0.08 * diagonal;
    const material = new THREE.MeshLambertMaterial({ color: srgb(rgb) });
    const shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.006 * diagonal, 0.006 * diagonal, length - head, 12), material);
    shaft.position.y = (length - head) / 2;
    const tip = new THREE.Mesh(new THREE.ConeGeometry(0.025 * diagonal, head, 20), material);
    tip.position.y = length - head / 2;
    const arrow = new THREE.Group();
    arrow.add(shaft, tip);
    arrow.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d);
    arrow.userData.dispose = () => { shaft.geometry.dispose(); tip.geometry.dispose(); material.dispose(); };
    return arrow;
  }

  // ---- camera: orthographic, turned about the target ----------------------------------------
  let zoom = 1;
  function resize() {
    const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h, false);
    const half = 0.62 * diagonal, aspect = w / h;
    camera.left = -half * Math.max(aspect, 1) / zoom;
    camera.right = half * Math.max(aspect, 1) / zoom;
    camera.top = half / Math.min(aspect, 1) / zoom;
    camera.bottom = -half / Math.min(aspect, 1) / zoom;
    camera.updateProjectionMatrix();
    requestRender();
  }
  function placeCamera() {
    const back = new THREE.Vector3(0, 0, 1).applyQuaternion(camera.quaternion);
    camera.position.copy(target).addScaledVector(back, cameraDistance);
    camera.updateMatrixWorld();
    requestRender();
  }
  // Camera axes (right, up, back) as a basis; `name` shows in the corner.
  function setView(right, up, back, name) {
    camera.quaternion.setFromRotationMatrix(new THREE.Matrix4().makeBasis(right, up, back));
    target.set(0, 0, 0);
    zoom = 1;
    resize();
    placeCamera();
    document.getElementById('viewname').textContent = name;
    document.querySelectorAll('#views button').forEach(b => b.classList.toggle('active', b.dataset.view === name));
  }
  function defaultView() {
    // Seen from (+1, -1, +0.8) with +Z up, as a part on a table.
    const back = new THREE.Vector3(1, -1, 0.8).normalize();
    const right = new THREE.Vector3(0, 0, 1).cross(back).normalize();
    const up = back.clone().cross(right);
    setView(right, up, back, 'overview');
  }
  // The spindle's view of setup k: R (row-major, R * direction = +Z) turns the part into the
  // machine frame, where the tool looks down -Z with machine X to the right and Y up. The camera's
  // axes in part coordinates are therefore the rows of R.
  function spindleView(k) {
    const R = plans[current].setups[k].rotation_to_z;
    const row = i => new THREE.Vector3(R[3 * i], R[3 * i + 1], R[3 * i + 2]);
    setView(row(0), row(1), row(2), 'setup ' + (k + 1) + ': down the tool axis');
  }

  let renderQueued = false;
  function requestRender() {
    if (renderQueued) return;
    renderQueued = true;
    requestAnimationFrame(() => { renderQueued = false; renderer.render(scene, camera); frames += 1; });
  }
  let frames = 0;

  // ---- pointer: turn, pan, zoom, hover -------------------------------------------------------
  const canvas = renderer.domElement;
  let drag = null;
  canvas.addEventListener('contextmenu', e => e.preventDefault());
  canvas.addEventListener('pointerdown', e => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.button === 1 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', e => { drag = null; canvas.releasePointerCapture(e.pointerId); });
  canvas.addEventListener('pointermove', e => {
    if (drag) {
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        const perPixel = (camera.right - camera.left) / canvas.clientWidth;
        const right = new THREE.Vector3(1, 0, 0).applyQuaternion(camera.quaternion);
        const up = new THREE.Vector3(0, 1, 0).applyQuaternion(camera.quaternion);
        target.addScaledVector(right, -dx * perPixel).addScaledVector(up, dy * perPixel);
      } else {
        // Trackball: horizontal motion turns about the screen's vertical, vertical motion about
        // its horizontal, both through the target.
        const rate = Math.PI / Math.max(300, canvas.clientHeight);
        const up = new THREE.Vector3(0, 1, 0).applyQuaternion(camera.quaternion);
        const right = new THREE.Vector3(1, 0, 0).applyQuaternion(camera.quaternion);
        const q = new THREE.Quaternion().setFromAxisAngle(up, -dx * rate)
          .multiply(new THREE.Quaternion().setFromAxisAngle(right, -dy * rate));
        camera.quaternion.premultiply(q).normalize();
      }
      document.getElementById('viewname').textContent = 'free view';
      document.querySelectorAll('#views button').forEach(b => b.classList.remove('active'));
      placeCamera();
      hideTip();
    } else {
      hover(e);
    }
  });
  canvas.addEventListener('pointerleave', hideTip);
  canvas.addEventListener('wheel', e => {
    e.preventDefault();
    zoom = Math.min(200, Math.max(0.05, zoom * Math.exp(-e.deltaY * 0.0015)));
    resize();
  }, { passive: false });

  const raycaster = new THREE.Raycaster();
  const tip = document.getElementById('tip');
  function hideTip() { tip.style.display = 'none'; }
  // The face under the canvas pixel (x, y), or null: {face, setup, text}.
  function pick(x, y) {
    const rect = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(2 * x / rect.width - 1, 1 - 2 * y / rect.height);
    raycaster.setFromCamera(ndc, camera);
    const meshes = groups.filter(g => g.mesh && g.mesh.visible).map(g => g.mesh);
    const hit = raycaster.intersectObjects(meshes, false)[0];
    if (!hit) return null;
    const group = groups.find(g => g.mesh === hit.object);
    const f = group.faces[hit.faceIndex];
    return { face: f, group: group.key, text: describe(f) };
  }
  function angleDeg(f, direction) {
    const d = new THREE.Vector3(direction[0], direction[1], direction[2]).normalize();
    const dot = normals[3 * f] * d.x + normals[3 * f + 1] * d.y + normals[3 * f + 2] * d.z;
    return Math.acos(Math.max(-1, Math.min(1, dot))) * 180 / Math.PI;
  }
  function describe(f) {
    const plan = plans[current];
    const s = faceStatus(plan, f);
    const lines = ['face ' + f];
    if (cadFace && cadFace[f] > 0) lines.push('CAD face Face' + cadFace[f]);
    if (s >= 0) {
      lines.push('setup ' + (s + 1));
      lines.push('angle to tool axis ' + angleDeg(f, plan.setups[s].direction).toFixed(1) + '°');
      if (faceScallop && current === 0) lines.push('scallop height ' + faceScallop[f].toPrecision(3));
    } else {
      const unreachable = plan.unreachable.indexOf(f) >= 0;
      lines.push(s === -2 ? 'invalid (degenerate or duplicate)' : unreachable ? 'unreachable from any direction' :
                 s === -1 ? 'unassigned (no setup reaches it)' : 'setup not known for this alternative');
      if (s !== -2) {
        plan.setups.forEach((st, k) => lines.push('angle to setup ' + (k + 1) + ' axis ' + angleDeg(f, st.direction).toFixed(1) + '°'));
      }
    }
    return lines.join('\n');
  }
  let hoverQueued = null;
  function hover(e) {
    const rect = canvas.getBoundingClientRect();
    const queued = hoverQueued;
    hoverQueued = { x: e.clientX - rect.left, y: e.clientY - rect.top };
    if (queued) return;
    requestAnimationFrame(() => {
      const p = hoverQueued;
      hoverQueued = null;
      const hit = pick(p.x, p.y);
      if (!hit) { hideTip(); return; }
      tip.textContent = hit.text;
      tip.style.display = 'block';
      tip.style.left = Math.min(p.x + 14, container.clientWidth - tip.offsetWidth - 4) + 'px';
      tip.style.top = Math.min(p.y + 14, container.clientHeight - tip.offsetHeight - 4) + 'px';
    });
  }

  // ---- side panel ----------------------------------------------------------------------------
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    Object.entries(attrs || {}).forEach(([k, v]) => { if (k === 'text') e.textContent = v; else e.setAttribute(k, v); });
    (children || []).forEach(c => e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c));
    return e;
  }
  function num(x, digits) { return typeof x === 'number' && isFinite(x) ? x.toPrecision(digits || 4) : '–'; }
  function pct(x) { return typeof x === 'number' && isFinite(x) ? (100 * x).toFixed(2) + ' %' : '–'; }
  function axisText(s) {
    if (typeof s.axis_angle_deg !== 'number') return '–';
    return (s.nearest_axis ? s.nearest_axis + ' ' : '') + s.axis_angle_deg.toFixed(1) + '°';
  }
  function swatch(rgb) { const s = el('span', { class: 'swatch' }); s.style.background = css(rgb); return s; }

  function fillSummary(plan) {
    const s = plan.summary, total = data.summary.total_area;
    const lines = [
      ['faces', el('span', { id: 'face-count', text: String(faceCount) })],
      ['coverage', pct(s.coverage)],
      ['served quality Q', num(s.served_quality, 6) + (total > 0 && typeof s.served_quality === 'number' ? ' (' + (s.served_quality / total).toFixed(4) + ' of the area)' : '')],
    ];
    if (typeof s.objective === 'number') lines.push(['objective E', num(s.objective, 6)]);
    if (data.summary.tool_radius > 0) lines.push(['tool radius', num(data.summary.tool_radius)]);
    if (data.summary.stepover > 0) lines.push(['stepover', num(data.summary.stepover)]);
    const frame = data.summary.part_frame;
    if (frame && Array.isArray(frame.x)) {
      // The axes the setups' "nearest axis" names, in the file's coordinates.
      const v = a => '(' + a.map(c => c.toFixed(3)).join(', ') + ')';
      lines.push(['part axes', 'X ' + v(frame.x) + ' Y ' + v(frame.y) + ' Z ' + v(frame.z) +
        (frame.from_planar_faces ? '' : ' (the file\'s: no planar faces)')]);
    }
    const box = document.getElementById('summary');
    box.textContent = '';
    box.appendChild(el('div', { class: 'muted', text: 'showing: ' + plan.name }));
    const table = el('table', {}, lines.map(([k, v]) => el('tr', {}, [el('td', { text: k }), el('td', {}, [v])])));
    box.appendChild(table);
  }

  function fillSetups(plan) {
    const table = document.getElementById('setups');
    table.textContent = '';
    const scallop = data.summary.stepover > 0;
    const head = [['', ''], ['faces', ''], ['area', 'share of the part\'s area machined by the setup'],
      ['patches', 'edge-connected patches'], ['axis', 'angle of the tool axis to the nearest axis of the part'],
      ['normals', 'angle of the face normals to the tool axis: area-weighted mean / max']];
    if (scallop) head.push(['scallop', 'largest scallop height at the stepover']);
    table.appendChild(el('tr', {}, head.map(([h, t]) => { const th = el('th', { text: h }); if (t) th.title = t; return th; })));
    const total = data.summary.total_area;
    plan.setups.forEach((s, k) => {
      const cells = [
        el('td', {}, [swatch(data.colors.setups[k % data.colors.setups.length]), String(k + 1)]),
        el('td', { class: 'faces', text: s.face_count !== undefined ? String(s.face_count) : '–' }),
        el('td', { text: total > 0 && typeof s.area === 'number' ? (100 * s.area / total).toFixed(1) + ' %' : '–' }),
        el('td', { text: s.patch_count !== undefined ? String(s.patch_count) : '–' }),
        // Angle of the tool axis to the nearest axis of the part's frame, when the plan reports it.
        el('td', { text: axisText(s) }),
        el('td', { text: typeof s.mean_angle_deg === 'number' ? s.mean_angle_deg.toFixed(0) + '° / ' + s.max_angle_deg.toFixed(0) + '°' : '–' }),
      ];
      if (scallop) cells.push(el('td', { text: num(s.max_scallop_height, 3) }));
      const row = el('tr', { 'data-setup': String(k) }, cells);
      const d = s.direction;
      row.title = 'setup ' + (k + 1) + ': area ' + num(s.area) + ', tool axis (' + d.map(x => x.toFixed(4)).join(', ') + ')';
      table.appendChild(row);
    });
    const rest = document.getElementById('others');
    rest.textContent = '';
    const count = key => { const g = groups.find(x => x.key === key); return g ? g.faces.length : 0; };
    [['unassigned', 'unassigned, reachable from some direction'], ['unreachable', 'unreachable from any direction'],
     ['invalid', 'invalid (degenerate or duplicate)']].forEach(([key, label]) => {
      const n = count(key);
      if (!n) return;
      rest.appendChild(el('tr', { 'data-group': key }, [el('td', {}, [swatch(data.colors[key]), label]),
        el('td', { class: 'faces', text: String(n) + ' faces' })]));
    });
  }

  function fillToggles() {
    const box = document.getElementById('toggles');
    box.textContent = '';
    const add = (key, label, color, apply) => {
      const input = el('input', { type: 'checkbox', id: 'toggle-' + key });
      input.checked = !hidden[key];
      input.addEventListener('change', () => { hidden[key] = !input.checked; apply(input.checked); requestRender(); });
      box.appendChild(el('div', { class: 'row' }, [input, el('label', { for: 'toggle-' + key }, color ? [swatch(color), label] : [label])]));
    };
    groups.filter(g => g.mesh).forEach(g => add(g.key, g.label, g.color, on => { g.mesh.visible = on; }));
    add('arrows', 'tool axes (arrows)', null, on => arrows.forEach(a => { a.visible = on; }));
  }

  function fillViews(plan) {
    const box = document.getElementById('views');
    box.textContent = '';
    const overview = el('button', { id: 'view-overview', 'data-view': 'overview', text: 'overview' });
    overview.addEventListener('click', defaultView);
    box.appendChild(overview);
    plan.setups.forEach((s, k) => {
      const b = el('button', { id: 'view-setup-' + (k + 1), 'data-view': 'setup ' + (k + 1) + ': down the tool axis' },
                   [swatch(data.colors.setups[k % data.colors.setups.length]), 'setup ' + (k + 1)]);
      b.title = 'look down the tool axis of setup ' + (k + 1) + ' as the spindle does';
      b.addEventListener('click', () => spindleView(k));
      box.appendChild(b);
    });
  }

  function fillAlternatives() {
    if (!alternativeView.length) return;
    document.getElementById('alternatives-block').hidden = false;
    const table = document.getElementById('alternatives');
    table.textContent = '';
    table.appendChild(el('tr', {}, ['', 'coverage', 'Q', 'axes'].map(h => el('th', { text: h }))));
    alternativeView.forEach((view, i) => {
      const p = plans[view];
      const b = el('button', { id: 'alternative-' + (i + 1), text: String(i + 1) + (view === 0 ? ' (plan)' : '') });
      b.classList.toggle('active', view === current);
      b.addEventListener('click', () => showPlan(view));
      const alt = data.alternatives[i];
      table.appendChild(el('tr', {}, [el('td', {}, [b]), el('td', { text: pct(alt.summary.coverage) }),
        el('td', { text: num(alt.summary.served_quality, 5) }), el('td', { text: alt.setups.map(axisText).join(', ') })]));
    });
  }

  function showPlan(i) {
    current = i;
    const plan = plans[i];
    buildGroups(plan);
    fillSummary(plan);
    fillSetups(plan);
    fillToggles();
    fillViews(plan);
    fillAlternatives();
    requestRender();
  }

  // ---- start ---------------------------------------------------------------------------------
  if (data.summary.mhp_feasible === false && data.summary.mhp_note) {
    document.getElementById('note').textContent = 'note: ' + data.summary.mhp_note;
  }
  showPlan(0);
  window.addEventListener('resize', resize);
  defaultView();

  // For tests and the curious: the state a person sees, in numbers.
  window.planPage = {
    faceCount: faceCount,
    drawnFaces: () => groups.reduce((n, g) => n + (g.mesh && g.mesh.visible ? g.faces.length : 0), 0),
    groupFaces: () => Object.fromEntries(groups.map(g => [g.key, g.faces.length])),
    cameraBasis: () => {
      const m = new THREE.Matrix4().makeRotationFromQuaternion(camera.quaternion).elements;
      return { right: [m[0], m[1], m[2]], up: [m[4], m[5], m[6]], back: [m[8], m[9], m[10]] };
    },
    pick: pick,
    frames: () => frames,
    showPlan: showPlan,
    revision: THREE.REVISION,
  };
  requestAnimationFrame(() => requestAnimationFrame(() => { document.body.dataset.ready = '1'; }));
})();
