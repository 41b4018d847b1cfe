#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (fuzz/fuzz_targets.cpp), from ../shared/data and the
project's sample scenes, written to OUT/<target>/. Small: real files are used whole where
they are small, cut down (a few hundred triangles) or re-encoded where a format has no real
file in the shared data (NRRD, STL, OFF, PLY, VTK).

    fuzz/make_seeds.py SHARED_DATA PROJECT_ROOT OUT
"""
import gzip
import json
import os
import struct
import sys

shared, root, out = sys.argv[1], sys.argv[2], sys.argv[3]


def put(target, name, data):
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), 'wb') as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def read(rel):
    p = os.path.join(shared, rel)
    return open(p, 'rb').read() if os.path.exists(p) else None


# NIfTI: small real label maps (gzip, with a CaretExtension), a raw reference volume.
for rel in ['totalsegmentator-ct-mr-examples/mr/example_seg_mr.nii.gz',
            'totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz',
            'dcm_qa_ts-transfer-syntaxes/Ref/1.nii']:
    b = read(rel)
    if b:
        put('nifti', os.path.basename(rel), b)
seg = read('totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz')
if seg:
    raw = gzip.decompress(seg)
    put('nifti', 'example_seg_raw.nii', raw)
    # The CaretExtension XML of its header extension, for the label-table target.
    vox = int(struct.unpack('<f', raw[108:112])[0])
    at = 352
    while at + 8 <= vox:
        esize, ecode = struct.unpack('<ii', raw[at:at + 8])
        if esize < 8:
            break
        put('label_table', 'caret_%d.xml' % at, b'\x01' + raw[at + 8:at + esize].rstrip(b'\0'))
        at += esize

# Label tables: the TSV sidecars and a Slicer colour table.
for rel in ['totalsegmentator-ct-mr-examples/mr/example_seg_mr.labels.tsv',
            'totalsegmentator-ct-mr-examples/ct/example_seg.labels.tsv']:
    b = read(rel)
    if b:
        put('label_table', os.path.basename(rel), b'\x00' + b)
put('label_table', 'slicer.ctbl', b'\x00# Color table file\n0 background 0 0 0 0\n1 liver 221 130 101 255\n2 spleen 157 108 162 255\n')

# NRRD: a 4x3x2 short volume, raw, gzip and ascii; detached; a two-layer .seg.nrrd.
vals = list(range(-12, 12))
raw16 = struct.pack('<24h', *vals)
head = ('NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: 4 3 2\n'
        'space directions: (1,0,0) (0,1.5,0) (0,0,2)\nkinds: domain domain domain\nendian: little\n'
        'space origin: (-10,20,30)\n')
put('nrrd', 'raw.nrrd', (head + 'encoding: raw\n\n').encode() + raw16)
put('nrrd', 'gzip.nrrd', (head + 'encoding: gzip\n\n').encode() + gzip.compress(raw16))
put('nrrd', 'ascii.nrrd', head + 'encoding: ascii\n\n' + ' '.join(map(str, vals)) + '\n')
put('nhdr', 'detached.nhdr', (head + 'encoding: raw\ndata file: input.raw\n\n').encode() + raw16)
put('nhdr', 'detached_gz.nhdr', (head + 'encoding: gzip\ndata file: input.raw\n\n').encode() + gzip.compress(raw16))
labels = bytes([0, 1, 1, 0, 2, 2, 0, 1, 1, 0, 0, 2] * 2)
seghead = ('NRRD0004\ntype: unsigned char\ndimension: 3\nspace: left-posterior-superior\nsizes: 4 3 2\n'
           'space directions: (1,0,0) (0,1,0) (0,0,1)\nkinds: domain domain domain\nencoding: raw\n'
           'space origin: (0,0,0)\nSegment0_ID:=liver\nSegment0_Name:=liver\nSegment0_LabelValue:=1\n'
           'Segment0_Layer:=0\nSegment0_Color:=0.8 0.5 0.4\nSegment1_ID:=spleen\nSegment1_Name:=spleen\n'
           'Segment1_LabelValue:=2\nSegment1_Layer:=0\nSegment1_Color:=0.6 0.4 0.6\n\n')
put('seg_nrrd', 'one_layer.seg.nrrd', seghead.encode() + labels)
put('nrrd', 'labels.nrrd', seghead.encode() + labels)
layered = seghead.replace('sizes: 4 3 2', 'sizes: 2 4 3 2').replace('dimension: 3', 'dimension: 4') \
    .replace('space directions: (1,0,0)', 'space directions: none (1,0,0)') \
    .replace('kinds: domain', 'kinds: list domain').replace('Segment1_Layer:=0', 'Segment1_Layer:=1') \
    .replace('Segment1_LabelValue:=2', 'Segment1_LabelValue:=1')
put('seg_nrrd', 'two_layers.seg.nrrd', layered.encode() + bytes(b for v in labels for b in (v == 1, v == 2)))

# DICOM: a mosaic in several transfer syntaxes, a JPEG 2000 CT slice.
for n in [1, 4, 5, 7, 9]:
    b = read('dcm_qa_ts-transfer-syntaxes/In/%d.dcm' % n)
    if b:
        put('dicom_file', '%d.dcm' % n, b)
ctdir = os.path.join(shared, 'totalsegmentator-ct-mr-examples/ct_dicom_series/example_ct_dicom')
if os.path.isdir(ctdir):
    put('dicom_file', 'ct_j2k.dcm', open(os.path.join(ctdir, sorted(os.listdir(ctdir))[0]), 'rb').read())


# Series assembly: flags, file count, then per file: dicom byte and 12 '|' fields.
def series_seed(files, flags=0):
    b = bytes([flags, len(files) - 1])
    for f in files:
        b += b'\x01' + '|'.join(f).encode() + b'|'
    return b + struct.pack('<dd', 1.0, -1024.0) + b'\x00'


def tags(z, uid='1.2.3', iop='1\\0\\0\\0\\1\\0', x=0.0):
    return [uid, '1.2', iop, '%g\\0\\%g' % (x, z), '4', '4', 'head', '0.5\\0.5', 'ORIGINAL\\PRIMARY', 'CT', '', 'ACME']


put('dicom_series', 'regular', series_seed([tags(z) for z in (0, 2, 4, 6)]))
put('dicom_series', 'uneven', series_seed([tags(z) for z in (0, 2, 6, 8)], flags=1))
put('dicom_series', 'tilted', series_seed([tags(z, x=0.3 * z) for z in (0, 2, 4, 6)], flags=1))
put('dicom_series', 'two_series', series_seed([tags(0), tags(2), tags(0, uid='9'), tags(3, uid='9')], flags=2))

# Multi-frame assembly (fuzz_targets.cpp dicomFrames): flags, MaximumFractionalValue, 4x4
# pixels, 4 frames (plain geometry byte, z in half millimetres, segment), 2 segments, pixels.
def frames_seed(flags, zs, segs):
    b = bytes([flags, 255, 3, 3, len(zs) - 1])
    for z, sg in zip(zs, segs):
        b += bytes([0, z & 0xff, sg])
    b += bytes([2, 1]) + b'liver|' + bytes([2]) + b'tumour|'
    return b + bytes((i * 7) % 2 for i in range(16 * len(zs)))


put('dicom_frames', 'seg_binary', frames_seed(2, [0, 6, 6, 12], [1, 1, 2, 1]))
put('dicom_frames', 'seg_fractional', frames_seed(2 | 4, [0, 6, 12, 18], [1, 2, 2, 1]))
put('dicom_frames', 'enhanced', frames_seed(0, [12, 0, 18, 6], [0, 0, 0, 0]))

# Meshes: the bunny's OBJ cut to 300 triangles, and that part in every other format.
obj = read('meshes/stanford-bunny-npm/bunny_from_npm.obj')
if obj:
    vs, fs = [], []
    for line in obj.decode().splitlines():
        p = line.split()
        if p and p[0] == 'v':
            vs.append(tuple(map(float, p[1:4])))
        elif p and p[0] == 'f':
            fs.append(tuple(int(x.split('/')[0]) - 1 for x in p[1:4]))
    fs = fs[:300]
    used = sorted({i for f in fs for i in f})
    remap = {old: new for new, old in enumerate(used)}
    vs = [vs[i] for i in used]
    fs = [tuple(remap[i] for i in f) for f in fs]
    put('mesh', 'bunny.obj', b'\x01' + ''.join('v %g %g %g\n' % v for v in vs).encode() +
        ''.join('f %d %d %d\n' % (a + 1, b + 1, c + 1) for a, b, c in fs).encode())
    put('mesh', 'bunny.off', b'\x02' + ('OFF\n%d %d 0\n' % (len(vs), len(fs)) + ''.join('%g %g %g\n' % v for v in vs) +
                                         ''.join('3 %d %d %d\n' % f for f in fs)).encode())
    stl = 'solid bunny\n'
    for f in fs:
        stl += 'facet normal 0 0 0\nouter loop\n' + ''.join('vertex %g %g %g\n' % vs[i] for i in f) + 'endloop\nendfacet\n'
    put('mesh', 'bunny_ascii.stl', b'\x00' + (stl + 'endsolid bunny\n').encode())
    binstl = b'\0' * 80 + struct.pack('<I', len(fs))
    for f in fs:
        binstl += struct.pack('<3f', 0, 0, 0) + b''.join(struct.pack('<3f', *vs[i]) for i in f) + b'\0\0'
    put('mesh', 'bunny_binary.stl', b'\x00' + binstl)
    put('mesh', 'bunny.ply', b'\x03' + ('ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n'
                                         'property float z\nelement face %d\nproperty list uchar int vertex_indices\n'
                                         'end_header\n' % (len(vs), len(fs)) + ''.join('%g %g %g\n' % v for v in vs) +
                                         ''.join('3 %d %d %d\n' % f for f in fs)).encode())
    put('mesh', 'bunny.vtk', b'\x04' + ('# vtk DataFile Version 3.0\nbunny\nASCII\nDATASET POLYDATA\nPOINTS %d float\n'
                                         % len(vs) + ''.join('%g %g %g\n' % v for v in vs) +
                                         'POLYGONS %d %d\n' % (len(fs), 4 * len(fs)) +
                                         ''.join('3 %d %d %d\n' % f for f in fs)).encode())
    put('mesh', 'bunny.vtp', b'\x05' + ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1">\n<PolyData>\n'
                                         '<Piece NumberOfPoints="%d" NumberOfPolys="%d">\n<Points>\n'
                                         '<DataArray type="Float32" NumberOfComponents="3" format="ascii">\n' %
                                         (len(vs), len(fs)) + ' '.join('%g %g %g' % v for v in vs) +
                                         '\n</DataArray>\n</Points>\n<Polys>\n'
                                         '<DataArray type="Int32" Name="connectivity" format="ascii">\n' +
                                         ' '.join('%d %d %d' % f for f in fs) +
                                         '\n</DataArray>\n<DataArray type="Int32" Name="offsets" format="ascii">\n' +
                                         ' '.join(str(3 * (i + 1)) for i in range(len(fs))) +
                                         '\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n').encode())

# Scenes and their transfer functions.
for name in sorted(os.listdir(os.path.join(root, 'sample_data'))):
    if name.endswith('.json'):
        text = open(os.path.join(root, 'sample_data', name), 'rb').read()
        put('scene', name, text)
        try:
            tf = json.loads(text).get('transfer_function')
            if tf is not None:
                put('transfer_function', name, json.dumps(tf))
        except ValueError:
            pass
put('transfer_function', 'points.json', json.dumps({'preset': 'ct-bone', 'window': 400, 'level': 40,
                                                     'points': [[0, 0, 0, 0, 0], [0.5, 1, 0.5, 0.2, 0.3], [1, 1, 1, 1, 1]]}))
