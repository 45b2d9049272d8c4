# Independent PCD reader (numpy) used by test_pointcloud to cross-check the C++ reader.
# Prints one line per file given on the command line:
#   path points finite sum_x sum_y sum_z sum_intensity ring_max t_min t_max rgb_xor
# Sums run over points whose x, y and z are finite; "-" marks a channel the file lacks.
import sys
import numpy as np

def lzf_decompress(data, out_len):
    out = bytearray()
    i, n = 0, len(data)
    while i < n:
        c = data[i]; i += 1
        if c < 32:
            out += data[i:i + c + 1]; i += c + 1
            continue
        length = c >> 5
        if length == 7:
            length += data[i]; i += 1
        ref = len(out) - ((c & 31) << 8) - data[i] - 1; i += 1
        length += 2
        if ref + length <= len(out):
            out += out[ref:ref + length]
        else:
            for k in range(length):
                out.append(out[ref + k])
    assert len(out) == out_len, (len(out), out_len)
    return bytes(out)

def read_pcd(path):
    raw = open(path, 'rb').read()
    pos, hdr = 0, {}
    while True:
        end = raw.index(b'\n', pos)
        line = raw[pos:end].decode().strip(); pos = end + 1
        if not line or line.startswith('#'):
            continue
        key, *vals = line.split()
        hdr[key] = vals
        if key == 'DATA':
            break
    names = hdr['FIELDS']; sizes = [int(s) for s in hdr['SIZE']]; types = hdr['TYPE']
    counts = [int(c) for c in hdr.get('COUNT', ['1'] * len(names))]
    npts = int(hdr['POINTS'][0])
    kind = {'F': 'f', 'I': 'i', 'U': 'u'}
    dts = [np.dtype('<' + kind[t] + str(s)) for t, s in zip(types, sizes)]
    cols = {}
    mode = hdr['DATA'][0]
    if mode == 'ascii':
        table = np.loadtxt(raw[pos:].decode().splitlines(), dtype=np.float64, ndmin=2)[:npts]
        c = 0
        for n, dt, k in zip(names, dts, counts):
            cols.setdefault(n, table[:, c].astype(dt) if dt.kind != 'u' or dt.itemsize != 4
                            else table[:, c].astype(np.uint64).astype(dt))
            c += k
    elif mode == 'binary':
        rec = np.dtype([('f%d' % i, dt, (k,)) for i, (dt, k) in enumerate(zip(dts, counts))])
        arr = np.frombuffer(raw, dtype=rec, count=npts, offset=pos)
        for i, n in enumerate(names):
            cols.setdefault(n, arr['f%d' % i][:, 0])
    else:
        csize, usize = np.frombuffer(raw, dtype='<u4', count=2, offset=pos)
        data = lzf_decompress(raw[pos + 8:pos + 8 + int(csize)], int(usize))
        off = 0
        for n, dt, k in zip(names, dts, counts):
            block = np.frombuffer(data, dtype=dt, count=npts * k, offset=off).reshape(npts, k)
            cols.setdefault(n, block[:, 0])
            off += dt.itemsize * k * npts
    return npts, cols

def fmt(v):
    return repr(float(v))

for path in sys.argv[1:]:
    npts, cols = read_pcd(path)
    x, y, z = (cols[k].astype(np.float32) for k in 'xyz')
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
    out = [path, str(npts), str(int(ok.sum()))]
    out += [fmt(np.sum(a[ok].astype(np.float64))) for a in (x, y, z)]
    out.append(fmt(np.sum(cols['intensity'][ok].astype(np.float32).astype(np.float64)))
               if 'intensity' in cols else '-')
    out.append(str(int(cols['ring'][ok].max())) if 'ring' in cols else '-')
    tname = next((n for n in ('t', 'time', 'timestamp') if n in cols), None)
    if tname:
        t = cols[tname][ok].astype(np.float64)
        if cols[tname].dtype.kind in 'iu':
            t = t * 1e-9
        out += [fmt(t.min()), fmt(t.max())]
    else:
        out += ['-', '-']
    cname = next((n for n in ('rgb', 'rgba') if n in cols), None)
    if cname:
        bits = cols[cname][ok].view(np.uint32) & 0xffffff
        out.append(str(int(np.bitwise_xor.reduce(bits))))
    else:
        out.append('-')
    print(' '.join(out))
