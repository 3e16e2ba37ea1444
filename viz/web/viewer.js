// The dfsr viewer (viz/src/html_viewer.cpp inlines this after three.js and OrbitControls).
// Reads the JSON in <script id="dfsr-data"> (docs/FORMATS.md, "HTML viewer").
(function () {
  'use strict';
  const D = JSON.parse(document.getElementById('dfsr-data').textContent);
  const W = window.innerWidth, H = window.innerHeight;
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(W, H);
  document.body.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const camera = new THREE.PerspectiveCamera(40, W / H, 0.01, 1e5);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  camera.add(sun);
  scene.add(camera);

  const P = D.palette;
  const mat = {
    complete: new THREE.MeshLambertMaterial({color: P.complete, transparent: true, opacity: 0.45,
                                             depthWrite: false, side: THREE.DoubleSide}),
    decomposed: new THREE.MeshLambertMaterial({color: P.decomposed, transparent: true,
                                               opacity: 0.15, depthWrite: false,
                                               side: THREE.DoubleSide}),
    piece: new THREE.MeshLambertMaterial({color: P.piece, transparent: true, opacity: 0.6,
                                          depthWrite: false, side: THREE.DoubleSide}),
    // Obstacles lie inside the translucent polytopes: drawn over them, last (an X-ray).
    obstacle: new THREE.MeshLambertMaterial({color: P.obstacle, depthTest: false,
                                             transparent: true, opacity: 1.0}),
    map: new THREE.MeshLambertMaterial({color: P.map}),
    graph: new THREE.LineBasicMaterial({color: P.graph, depthTest: false}),
  };
  const edgeMat = {};
  for (const s of ['complete', 'decomposed', 'piece'])
    edgeMat[s] = new THREE.LineBasicMaterial({color: new THREE.Color(P[s]).multiplyScalar(0.5)});
  const STATES = ['complete', 'decomposed', 'piece'];

  // One BufferGeometry (and its outline) per distinct polytope, made when first shown.
  const geoms = [];
  function geometryOf(i) {
    if (geoms[i]) return geoms[i];
    const g = D.geometries[i], pos = [];
    for (const f of g.f)
      for (let k = 1; k + 1 < f.length; ++k)
        for (const v of [f[0], f[k], f[k + 1]]) pos.push(g.v[3 * v], g.v[3 * v + 1], g.v[3 * v + 2]);
    const mesh = new THREE.BufferGeometry();
    mesh.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    mesh.computeVertexNormals();
    const edges = [];
    for (const f of g.f)
      for (let k = 0; k < f.length; ++k) {
        const a = f[k], b = f[(k + 1) % f.length];
        edges.push(g.v[3 * a], g.v[3 * a + 1], g.v[3 * a + 2], g.v[3 * b], g.v[3 * b + 1],
                   g.v[3 * b + 2]);
      }
    const outline = new THREE.BufferGeometry();
    outline.setAttribute('position', new THREE.Float32BufferAttribute(edges, 3));
    return (geoms[i] = {mesh: mesh, outline: outline});
  }

  const layers = {complete: true, decomposed: false, piece: true, graph: true, obstacles: true,
                  map: false};
  const groups = {};
  for (const k of Object.keys(layers)) {
    groups[k] = new THREE.Group();
    scene.add(groups[k]);
  }

  // Map voxels: one instanced box, static.
  if (D.voxels && D.voxels.c.length) {
    const s = D.voxels.size, n = D.voxels.c.length / 3;
    const box = new THREE.InstancedMesh(new THREE.BoxGeometry(s, s, s), mat.map, n);
    const m = new THREE.Matrix4();
    for (let i = 0; i < n; ++i) {
      m.makeTranslation(D.voxels.c[3 * i], D.voxels.c[3 * i + 1], D.voxels.c[3 * i + 2]);
      box.setMatrixAt(i, m);
    }
    groups.map.add(box);
  }

  function clear(group) {
    while (group.children.length) {
      const c = group.children.pop();
      if (c.userData.own) c.geometry.dispose();
    }
  }

  const unitBox = new THREE.BoxGeometry(2, 2, 2);
  let current = -1;
  function showFrame(k) {
    current = k;
    const f = D.frames[k];
    for (const s of STATES) clear(groups[s]);
    clear(groups.graph);
    clear(groups.obstacles);
    for (const [g, state, id] of f.p) {
      const name = STATES[state], geo = geometryOf(g);
      const mesh = new THREE.Mesh(geo.mesh, mat[name]);
      mesh.userData.node = id;
      groups[name].add(mesh);
      groups[name].add(new THREE.LineSegments(geo.outline, edgeMat[name]));
    }
    if (f.g.length) {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.Float32BufferAttribute(f.g, 3));
      const lines = new THREE.LineSegments(geo, mat.graph);
      lines.renderOrder = 1;  // Over the transparent polytopes.
      lines.userData.own = true;
      groups.graph.add(lines);
    }
    for (const o of f.o) {
      const box = new THREE.Mesh(unitBox, mat.obstacle);
      const r = o.slice(3, 12), m = new THREE.Matrix4();
      m.set(r[0], r[1], r[2], o[0], r[3], r[4], r[5], o[1], r[6], r[7], r[8], o[2], 0, 0, 0, 1);
      m.multiply(new THREE.Matrix4().makeScale(o[12], o[13], o[14]));
      box.matrixAutoUpdate = false;
      box.renderOrder = 2;
      box.matrix.copy(m);
      groups.obstacles.add(box);
    }
    const counts = [0, 0, 0];
    for (const p of f.p) counts[p[1]]++;
    document.getElementById('info').textContent =
        'frame ' + (k + 1) + '/' + D.frames.length + '  t = ' + f.t.toFixed(2) + ' s  ' +
        counts[0] + ' complete, ' + counts[1] + ' decomposed, ' + counts[2] + ' pieces, ' +
        f.g.length / 12 + ' edges, ' + f.o.length + ' obstacles';
    document.getElementById('time').value = k;
  }

  // file://...html#show=map,decomposed turns those layers on at load (e.g. for a screenshot).
  const shown = /show=([a-z,]+)/.exec(window.location.hash);
  if (shown) for (const k of shown[1].split(',')) if (k in layers) layers[k] = true;

  // The controls panel: a checkbox per layer, a time slider and a play button.
  const panel = document.getElementById('panel');
  for (const k of Object.keys(layers)) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = layers[k];
    box.id = 'layer-' + k;
    box.onchange = () => { groups[k].visible = box.checked; };
    groups[k].visible = layers[k];
    label.appendChild(box);
    label.appendChild(document.createTextNode(' ' + k + ' '));
    panel.appendChild(label);
  }
  const slider = document.getElementById('time');
  slider.max = D.frames.length - 1;
  slider.oninput = () => showFrame(parseInt(slider.value, 10));
  let playing = null;
  document.getElementById('play').onclick = () => {
    if (playing) { clearInterval(playing); playing = null; return; }
    playing = setInterval(() => showFrame((current + 1) % D.frames.length), 100);
  };

  // The camera looks at the whole scene from the south-west, above.
  const b = D.bounds, c = new THREE.Vector3((b[0] + b[3]) / 2, (b[1] + b[4]) / 2, (b[2] + b[5]) / 2);
  const r = 0.5 * Math.hypot(b[3] - b[0], b[4] - b[1], b[5] - b[2]) || 1;
  controls.target.copy(c);
  camera.position.set(c.x - 1.2 * r, c.y - 1.6 * r, c.z + 1.4 * r);
  controls.update();
  // file://...html#frame=K opens at frame K (0-based; clamped).
  const asked = /frame=(\d+)/.exec(window.location.hash);
  showFrame(asked ? Math.min(parseInt(asked[1], 10), D.frames.length - 1) : 0);
  function animate() {
    requestAnimationFrame(animate);
    controls.update();
    renderer.render(scene, camera);
  }
  animate();
  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
  });
  document.title = D.title + ' (ready)';
})();
