#pragma once
// Shared by the pickle tests: a Python script that writes the same rich value with each
// protocol, and the checks of what the C++ reader must see in it.

#include <string>

namespace s4d::test {

// Python code defining `value` (uses numpy as np, collections); the tests append their
// own dump/load lines.
inline const char* kRichValuePython = R"PY(
import collections, pickle, sys
import numpy as np
shared = [1, 2]
value = {
    'none': None, 't': True, 'f': False, 'i': 7, 'neg': -300, 'i32': -2**31, 'big': 2**40,
    'min': -2**63, 'max': 2**63 - 1, 'fl': 1.5, 'negfl': -0.1,
    's': 'h\u00e9llo \u2713 \U0001F600', 'b': b'\x00\xffab', 'ba': bytearray(b'xy'), 'eb': b'',
    'nested': [1, [2, [3, []]], (), (1,), (1, 2, 3, 4)], 'empty': [],
    'ragged': [[], np.zeros((2, 3)), []],
    3: 'int key', (1, 2): 'tuple key',
    'od': collections.OrderedDict([('z', 1), ('a', 2)]),
    'fortran': np.asfortranarray(np.arange(12.0).reshape(3, 4)),
    'obj': np.array([1, 'a', None], dtype=object),
    'sc_f8': np.float64(1.5), 'sc_i8': np.int64(-3), 'sc_f4': np.float32(0.25),
    'sc_b': np.bool_(True), 'zero_d': np.array(2.5), 'empty_arr': np.zeros((0, 3)),
    'shared1': shared, 'shared2': shared,
    'long_list': list(range(2500)),
    'big_arr': np.arange(20000.0),
}
for name in ['bool', 'i1', 'i2', 'i4', 'i8', 'u1', 'u2', 'u4', 'u8', 'f2', 'f4', 'f8', '>f8', '>i4', '>u2']:
    value['a_' + name] = np.arange(6).reshape(2, 3).astype(name)
)PY";

inline const char* kDTypeNames[] = {"bool", "i1", "i2", "i4", "i8",  "u1",  "u2", "u4",
                                    "u8",   "f2", "f4", "f8", ">f8", ">i4", ">u2"};

}  // namespace s4d::test
