#!/usr/bin/python3
"""Writes the small seed files of tests/fuzz/corpus/ (run with Debian's python3: numpy).

Real files from ../shared/testdata are copied or cut to a few lines; the rest are written
here so every encoding a parser knows has a seed. Re-running rewrites the same files."""
import io, json, os, pickle, shutil, sqlite3, struct, sys
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
testdata = os.path.abspath(os.path.join(here, '..', '..', '..', 'shared', 'testdata'))
corpus = os.path.join(here, 'corpus')


def put(parser, name, data):
    os.makedirs(os.path.join(corpus, parser), exist_ok=True)
    mode = 'wb' if isinstance(data, bytes) else 'w'
    with open(os.path.join(corpus, parser, name), mode) as f:
        f.write(data)


def head_lines(path, n):
    with open(path, 'rb') as f:
        return b''.join(f.readlines()[:n])


# PCD: the real bunny (ascii) plus small binary / binary_compressed-like variants.
shutil.copy(os.path.join(testdata, 'lidar/pcl_testdata/bun0.pcd'), os.path.join(corpus, 'pcd'))
pts = np.arange(30, dtype=np.float32).reshape(10, 3)
hdr = ('# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n'
       'WIDTH 10\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA binary\n')
put('pcd', 'binary_xyz.pcd', hdr.encode() + pts.tobytes())
hdr2 = hdr.replace('FIELDS x y z', 'FIELDS x y z intensity ring').replace(
    'SIZE 4 4 4', 'SIZE 4 4 4 4 2').replace('TYPE F F F', 'TYPE F F F F U').replace(
    'COUNT 1 1 1', 'COUNT 1 1 1 1 1').replace('binary', 'ascii')
put('pcd', 'ascii_ring.pcd', hdr2 + ''.join('%d %d %d 0.5 %d\n' % (i, i, i, i % 4)
                                             for i in range(10)))

# PLY: ascii and binary, a cloud and a mesh.
put('ply', 'cloud_ascii.ply', 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n'
    'property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n')
verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype='<f4')
mesh = (b'ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n'
        b'property float y\nproperty float z\nelement face 2\n'
        b'property list uchar uint vertex_indices\nend_header\n' + verts.tobytes() +
        struct.pack('<B3I', 3, 0, 1, 2) + struct.pack('<B3I', 3, 1, 3, 2))
put('ply', 'mesh_binary_le.ply', mesh)
put('ply', 'cloud_binary_be.ply', b'ply\nformat binary_big_endian 1.0\nelement vertex 2\n'
    b'property double x\nproperty double y\nproperty double z\nproperty uchar red\n'
    b'end_header\n' + np.array([[1, 2, 3], [4, 5, 6]], '>f8').tobytes()[:24] + b'\x07' +
    np.array([[1, 2, 3], [4, 5, 6]], '>f8').tobytes()[24:] + b'\x08')

# Pickles: a SLOPER4D-like label dict (protocol 2 and 4), plain values, protocol 0.
n = 3
labels = {
    'framerate': 20, 'length': n, 'frame_num': list(range(n)),
    'lidar_traj': np.zeros((n, 9)), 'lidar_fname': ['%06d' % i for i in range(n)],
    'first_person': {'beta': np.zeros(10, np.float32), 'gender': 'male',
                     'pose': np.zeros((n, 72), np.float32), 'trans': np.zeros((n, 3)),
                     'mocap_trans': np.zeros((n, 3))},
}
put('pickle', 'labels_p2.pkl', pickle.dumps(labels, protocol=2))
put('pickle', 'labels_p4.pkl', pickle.dumps(labels, protocol=4))
put('pickle', 'values_p0.pkl', pickle.dumps({'a': [1, 2.5, 'x', None, True], 'b': (1, b'zz')},
                                            protocol=0))
put('pickle', 'array_f2.pkl', pickle.dumps(np.arange(6, dtype=np.float16).reshape(2, 3),
                                           protocol=5))

# npz: stored and deflated archives, and a bare .npy.
for name, fn in (('stored.npz', np.savez), ('deflated.npz', np.savez_compressed)):
    b = io.BytesIO()
    fn(b, poses=np.ones((2, 72), np.float32), names=np.array(['a', 'bc']),
       ints=np.arange(5, dtype='>i8'))
    put('npz', name, b.getvalue())
b = io.BytesIO()
np.save(b, np.asfortranarray(np.arange(12, dtype=np.float64).reshape(3, 4)))
put('npz', 'fortran.npy', b.getvalue())

# BVH: the real test file cut to its hierarchy and two frames, and a tiny hand-made one.
with open(os.path.join(testdata, 'bvh/mocapbank_test.bvh'), 'rb') as f:
    lines = f.read().split(b'\n')
motion = next(i for i, l in enumerate(lines) if l.startswith(b'MOTION'))
cut = lines[:motion + 1] + [b'Frames: 2', lines[motion + 2]] + lines[motion + 3:motion + 5]
put('bvh', 'mocapbank_2frames.bvh', b'\n'.join(cut) + b'\n')
put('bvh', 'tiny.bvh', 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition '
    'Yposition Zposition Zrotation Xrotation Yrotation\n JOINT Leg\n {\n  OFFSET 0 -1 0\n'
    '  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -1 0\n  }\n'
    ' }\n}\nMOTION\nFrames: 2\nFrame Time: 0.008333\n0 1 0 0 0 0 10 20 30\n'
    '0 1 0 5 5 5 0 0 0\n')

# COCO: real ground truth cut to a few images, real results cut to a few entries.
with open(os.path.join(testdata, 'coco/test_coco.json')) as f:
    gt = json.load(f)
ids = [im['id'] for im in gt['images'][:2]]
small = {'images': gt['images'][:2], 'categories': gt['categories'],
         'annotations': [a for a in gt['annotations'] if a['image_id'] in ids][:4]}
put('coco_json', 'gt_small.json', json.dumps(small))
with open(os.path.join(testdata, 'coco/person_keypoints_val2014_fakekeypoints100_results.json')) as f:
    res = json.load(f)
put('coco_json', 'results_small.json', json.dumps(res[:3]))
put('coco_json', 'boxes.json', json.dumps([{'image_id': 1, 'category_id': 1,
                                            'bbox': [1, 2, 3, 4], 'score': 0.9}]))

# MOT text: real files cut.
put('mot_text', 'tud_campus_gt.txt', head_lines(os.path.join(testdata, 'mot/TUD-Campus/gt.txt'), 30))
put('mot_text', 'tud_stadtmitte_test.txt',
    head_lines(os.path.join(testdata, 'mot/TUD-Stadtmitte/test.txt'), 30))

# Trajectories: TUM and KITTI cut, a SLOPER4D lidar_trajectory and capture-time poses.
put('trajectory', 'tum.txt', head_lines(os.path.join(
    testdata, 'trajectories/tum_fr1_xyz/freiburg1_xyz-groundtruth.txt'), 10))
put('trajectory', 'kitti.txt', head_lines(os.path.join(
    testdata, 'trajectories/kitti_00/KITTI_00_gt.txt'), 6))
put('trajectory', 'sloper4d.txt', ''.join('%d %.6f 0.000000 1.000000 0 0 0 1 %.3f\n' %
                                          (i, i * 0.1, 1600000000 + i * 0.1) for i in range(6)))
put('trajectory', 'capture_time.txt', head_lines(os.path.join(
    testdata, 'lidar/pjlab_top_center_seq5/top_center_lidar-pose.txt'), 5))

# dataset_params.json as FORMATS.md describes it.
put('dataset_params', 'params.json', json.dumps({
    'lidar_sync': [10.5, 200.0], 'mocap_sync': [3.25, 192.75], 'rgb_sync': [5, 195],
    'lidar_framerate': 20, 'mocap_framerate': 100, 'rgb_framerate': 30,
    'lost_frames': [17, 120.0],
    'first_person': {'betas': [[0.1] * 10], 'gender': 'female'},
    'RGB_info': {'width': 1920, 'height': 1080, 'intrinsics': [599.6, 599.6, 971.1, 540.5]},
    'unknown_key': {'kept': True}}, indent=2))
put('dataset_params', 'minimal.json', '{}')

# Project files: a version-1 project as the first release wrote it (see
# tests/core/project/test_project_files.cpp); the current version is added by fuzz.sh,
# which runs s4d_crash_session for a few steps.
path = os.path.join(corpus, 'project', 'v1.s4dproj')
if os.path.exists(path):
    os.remove(path)
db = sqlite3.connect(path)
db.executescript('''
PRAGMA application_id=1395934288;
CREATE TABLE meta(key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE annotations(kind TEXT NOT NULL, key TEXT NOT NULL, value TEXT NOT NULL,
  updated_at TEXT NOT NULL, PRIMARY KEY(kind, key)) WITHOUT ROWID;
CREATE TABLE history(seq INTEGER PRIMARY KEY, type TEXT NOT NULL, text TEXT NOT NULL,
  payload TEXT NOT NULL, created_at TEXT NOT NULL);
CREATE TABLE history_state(id INTEGER PRIMARY KEY CHECK(id = 1), applied_seq INTEGER NOT NULL,
  clean_seq INTEGER);
PRAGMA user_version=1;
''')
db.execute("INSERT INTO annotations VALUES('sync.peak', 'lidar/0', '{\"time\":4.5}', 'x')")
db.execute("INSERT INTO history VALUES(1, 'set_annotation', 'Move', ?, 'x')", (json.dumps(
    {'kind': 'sync.peak', 'key': 'lidar/0', 'text': 'Move', 'new': {'time': 4.5},
     'old': {'time': 4.0}}),))
db.execute("INSERT INTO history_state VALUES(1, 1, NULL)")
db.commit()
db.execute('VACUUM')
db.close()
print('corpus written to', corpus)
