// Loads a BVH file with three.js's own BVHLoader (Debian libjs-three, r111) and prints the
// world position of every bone (End Sites included, file order) at the requested frames, as
// JSON: {"frames": [[[x, y, z], ...], ...]}. Used by tests/io/threejs_test.cpp to check that
// three.js reads our BVH exactly as our forward kinematics means it.
//   node tools/threejs/bvh_positions.js FILE.bvh 0 10 25
'use strict';
const fs = require('fs');
const dir = process.env.THREE_DIR || '/usr/share/javascript/three';
const THREE = require(dir + '/three.min.js');
// The examples/js loaders are UMD bundles that would require('./three') under CommonJS; run
// as a plain script they take their global branch and extend the global THREE.
global.THREE = THREE;
require('vm').runInThisContext(fs.readFileSync(dir + '/examples/js/loaders/BVHLoader.js', 'utf8'));

const [file, ...frameArgs] = process.argv.slice(2);
const result = new THREE.BVHLoader().parse(fs.readFileSync(file, 'utf8'));
const bones = result.skeleton.bones;
const root = bones[0];
// The clip's tracks are named ".bones[Name].position": they bind to an object's skeleton, as
// they would to a SkinnedMesh; the bones hang below it.
const holder = new THREE.Object3D();
holder.skeleton = result.skeleton;
holder.add(root);
const mixer = new THREE.AnimationMixer(holder);
// Played once and held at the end: a looping action would wrap the last frame to the first.
const action = mixer.clipAction(result.clip);
action.setLoop(THREE.LoopOnce);
action.clampWhenFinished = true;
action.play();
const frameTime = result.clip.tracks.length > 0 && result.clip.tracks[0].times.length > 1
    ? result.clip.tracks[0].times[1] - result.clip.tracks[0].times[0] : 0;
const out = [];
for (const f of frameArgs.map(Number)) {
  mixer.setTime(f * frameTime);
  holder.updateMatrixWorld(true);
  const v = new THREE.Vector3();
  out.push(bones.map((b) => { b.getWorldPosition(v); return [v.x, v.y, v.z]; }));
}
process.stdout.write(JSON.stringify({bones: bones.map((b) => b.name), frames: out}) + '\n');
