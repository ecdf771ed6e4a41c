"""Protobuf wire format for the big packed arrays, done with numpy.

protobuf's Python API moves a repeated field one value at a time (about 0.5 s for the 4M values of a
1M-triangle mesh each way); here a packed field is one numpy pass. Doubles go on the wire as raw little-endian
bytes (np.frombuffer / tobytes); integers are varints, 1 to 10 bytes each, encoded and decoded below on whole
arrays. Field numbers and types come from the generated descriptors, so nothing here repeats the .proto.

Only the packed numeric arrays are hand-encoded: everything else (field, options, metrics, timings) goes through
the generated messages, and a message is the concatenation of its records, so the two kinds of bytes join.
"""

import numpy as np
from google.protobuf.descriptor import FieldDescriptor

_U64 = np.uint64
_WIRE_VARINT, _WIRE_FIXED64, _WIRE_LENGTH, _WIRE_FIXED32 = 0, 1, 2, 5

_VARINT_TYPES = {
    FieldDescriptor.TYPE_UINT32: np.uint32,
    FieldDescriptor.TYPE_INT32: np.int32,
    FieldDescriptor.TYPE_UINT64: np.uint64,
    FieldDescriptor.TYPE_INT64: np.int64,
    FieldDescriptor.TYPE_ENUM: np.int32,
    FieldDescriptor.TYPE_BOOL: np.bool_,
}
_FIXED_TYPES = {
    FieldDescriptor.TYPE_DOUBLE: np.dtype("<f8"),
    FieldDescriptor.TYPE_FLOAT: np.dtype("<f4"),
    FieldDescriptor.TYPE_FIXED64: np.dtype("<u8"),
    FieldDescriptor.TYPE_FIXED32: np.dtype("<u4"),
    FieldDescriptor.TYPE_SFIXED64: np.dtype("<i8"),
    FieldDescriptor.TYPE_SFIXED32: np.dtype("<i4"),
}

# _CONTINUATION[n]: the 0x80 bits of the first n − 1 bytes of an n-byte varint, as a little-endian uint64.
_CONTINUATION = np.array([sum(0x80 << (8 * i) for i in range(n - 1)) for n in range(9)], dtype=np.uint64)
# _LOW_GROUPS[n]: the low 7·n bits, the value held by the first n groups of a varint.
_LOW_GROUPS = np.array([(1 << (7 * n)) - 1 for n in range(6)], dtype=np.uint64)


def _is_packable(field):
    return field.label == FieldDescriptor.LABEL_REPEATED and (
        field.type in _VARINT_TYPES or field.type in _FIXED_TYPES)


# ---------------------------------------------------------------------------------------------------------------
# Varints of whole arrays


def encode_varint(value):
    """One non-negative integer (a tag or a length) as varint bytes."""
    out = bytearray()
    while value >= 0x80:
        out.append((value & 0x7F) | 0x80)
        value >>= 7
    out.append(value)
    return bytes(out)


def encode_varints(values):
    """The concatenated varints of an integer array, as protobuf writes a packed field (negative values of a
    signed type take 10 bytes, sign-extended to 64 bits)."""
    x = np.asarray(values).ravel()
    if x.size == 0:
        return b""
    if x.dtype.kind == "i" and x.min() < 0:
        return _encode_long_varints(x.astype(np.int64).view(np.uint64))
    x = x.astype(np.uint64, copy=False)
    if int(x.max()) >= 1 << 35:
        return _encode_long_varints(x)
    # Values below 2**35 take at most 5 groups of 7 bits: spread the groups of each value into the bytes of one
    # uint64 (group k to byte k), set the continuation bits, and keep the first `lengths` bytes of each.
    lengths = np.ones(x.size, dtype=np.uint8)
    for bits in (7, 14, 21, 28):
        lengths += x >= _U64(1 << bits)
    width = int(lengths.max())
    spread = x & _U64(0x7F)
    for k in range(1, width):
        spread |= (x << _U64(k)) & _U64(0x7F << (8 * k))
    spread |= _CONTINUATION[lengths]
    value_bytes = spread.view(np.uint8).reshape(-1, 8)[:, :width]
    if lengths.min() == width:
        return value_bytes.tobytes()
    return value_bytes[np.arange(width, dtype=np.uint8) < lengths[:, None]].tobytes()


def _encode_long_varints(x):
    """encode_varints for uint64 values of any size (up to 10 bytes each), one column of groups at a time."""
    groups = np.empty((x.size, 10), dtype=np.uint8)
    lengths = np.ones(x.size, dtype=np.uint8)
    for k in range(10):
        shifted = x >> _U64(7 * k)
        groups[:, k] = (shifted & _U64(0x7F)).astype(np.uint8)
        if k:
            lengths += (shifted != 0).astype(np.uint8)
    columns = np.arange(10, dtype=np.uint8)[None, :]
    groups |= (columns < lengths[:, None] - 1).astype(np.uint8) << 7
    return groups[columns < lengths[:, None]].tobytes()


def decode_varints(buffer, dtype):
    """The integers of a packed varint field, as `dtype`. Like protobuf, a 32-bit type keeps the low 32 bits.
    Raises ValueError for a truncated varint."""
    b = np.frombuffer(buffer, dtype=np.uint8)
    if b.size == 0:
        return np.empty(0, dtype=dtype)
    ends = np.flatnonzero(b < 0x80)
    if ends.size == 0 or ends[-1] != b.size - 1:
        raise ValueError("a packed field ends inside a varint")
    starts = np.empty_like(ends)
    starts[0] = 0
    starts[1:] = ends[:-1] + 1
    lengths = ends - starts + 1
    if np.dtype(dtype).itemsize <= 4 or int(lengths.max()) <= 5:
        values = _decode_short(b, starts, lengths)
    else:
        values = _decode_long(b, starts, lengths)
    return values.astype(dtype)


def _decode_short(b, starts, lengths):
    """The low 35 bits of each varint (all a 32-bit value needs): read the 8 bytes from each start as one uint64
    (an unaligned strided view over a padded copy) and squeeze out the continuation bits."""
    padded = np.zeros(b.size + 8, dtype=np.uint8)
    padded[: b.size] = b
    windows = np.ndarray((b.size,), dtype="<u8", buffer=padded, strides=(1,))[starts]
    values = windows & _U64(0x7F)
    for k in range(1, 5):
        values |= (windows >> _U64(k)) & _U64(0x7F << (7 * k))
    return values & _LOW_GROUPS[np.minimum(lengths, 5)]


def _decode_long(b, starts, lengths):
    values = np.zeros(starts.size, dtype=np.uint64)
    for k in range(int(lengths.max())):
        longer = np.flatnonzero(lengths > k)
        values[longer] |= (b[starts[longer] + k] & 0x7F).astype(np.uint64) << _U64(7 * k)
    return values


# ---------------------------------------------------------------------------------------------------------------
# Records


def packed_record(field, values):
    """The bytes of repeated numeric `field` (a FieldDescriptor) holding `values`, packed; b"" when empty."""
    if field.type in _FIXED_TYPES:
        payload = np.ascontiguousarray(values, dtype=_FIXED_TYPES[field.type]).tobytes()
    else:
        payload = encode_varints(values)
    if not payload:
        return b""
    return encode_varint(field.number << 3 | _WIRE_LENGTH) + encode_varint(len(payload)) + payload


def message_record(field_number, payload):
    """The bytes of a length-delimited field (a sub-message) with these payload bytes."""
    return encode_varint(field_number << 3 | _WIRE_LENGTH) + encode_varint(len(payload)) + payload


def _read_varint(data, pos):
    result = shift = 0
    while True:
        if pos >= len(data):
            raise ValueError("the message ends inside a varint")
        byte = data[pos]
        pos += 1
        result |= (byte & 0x7F) << shift
        if byte < 0x80:
            return result, pos
        shift += 7
        if shift >= 70:
            raise ValueError("a varint is longer than 10 bytes")


def _skip(data, pos, wire_type):
    if wire_type == _WIRE_VARINT:
        return _read_varint(data, pos)[1]
    if wire_type == _WIRE_FIXED64:
        return pos + 8
    if wire_type == _WIRE_FIXED32:
        return pos + 4
    if wire_type == _WIRE_LENGTH:
        length, pos = _read_varint(data, pos)
        return pos + length
    raise ValueError(f"unsupported wire type {wire_type}")


def parse_with_arrays(message_class, data):
    """Parses `data` as `message_class`, with its repeated numeric fields as numpy arrays.

    Returns (message, arrays): `arrays` maps each repeated numeric field's name to a numpy array (empty when the
    field is absent); `message` is the message parsed from every other record, by protobuf, with those fields
    left empty. Raises ValueError for malformed bytes."""
    descriptor = message_class.DESCRIPTOR
    packable = {f.number: f for f in descriptor.fields if _is_packable(f)}
    chunks = {f.number: [] for f in packable.values()}
    view = memoryview(data)
    rest = []
    unpacked_seen = False
    pos = 0
    while pos < len(view):
        start = pos
        key, pos = _read_varint(view, pos)
        number, wire_type = key >> 3, key & 7
        if number in packable and wire_type == _WIRE_LENGTH:
            length, pos = _read_varint(view, pos)
            if pos + length > len(view):
                raise ValueError(f"field {packable[number].name} runs past the end of the message")
            chunks[number].append(view[pos : pos + length])
            pos += length
            continue
        pos = _skip(view, pos, wire_type)
        if pos > len(view):
            raise ValueError("a field runs past the end of the message")
        unpacked_seen |= number in packable
        rest.append(view[start:pos])
    if unpacked_seen:  # legal (a parser must accept both encodings) but never written by our server
        return _parse_slowly(message_class, data, packable.values())
    message = message_class.FromString(b"".join(rest))
    arrays = {}
    for number, field in packable.items():
        parts = [_decode_payload(field, chunk) for chunk in chunks[number]]
        arrays[field.name] = (parts[0] if len(parts) == 1 else
                              np.concatenate(parts) if parts else np.empty(0, dtype=_dtype_of(field)))
    return message, arrays


def _parse_slowly(message_class, data, fields):
    message = message_class.FromString(bytes(data))
    arrays = {}
    for field in fields:
        arrays[field.name] = np.array(getattr(message, field.name), dtype=_dtype_of(field))
        message.ClearField(field.name)
    return message, arrays


def _dtype_of(field):
    return _FIXED_TYPES[field.type].newbyteorder("=") if field.type in _FIXED_TYPES else _VARINT_TYPES[field.type]


def _decode_payload(field, chunk):
    if field.type in _FIXED_TYPES:
        dtype = _FIXED_TYPES[field.type]
        if len(chunk) % dtype.itemsize:
            raise ValueError(f"packed field {field.name} has {len(chunk)} bytes, not a multiple of {dtype.itemsize}")
        return np.frombuffer(chunk, dtype=dtype).astype(_dtype_of(field))  # a writable, aligned copy
    return decode_varints(chunk, _VARINT_TYPES[field.type])
