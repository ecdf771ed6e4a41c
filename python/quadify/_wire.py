"""Protobuf wire format for the big packed arrays, done with numpy.

protobuf's Python API moves a repeated field one value at a time, a Python object each; here a packed field takes
a few numpy passes over whole arrays. Doubles go on the wire as raw little-endian bytes (np.frombuffer, buffers
joined as they are); integers are varints, 1 to 10 bytes each, encoded and decoded below on whole arrays. Field
numbers and types come from the generated descriptors, so nothing here repeats the .proto (docs/PERFORMANCE.md
has the figures).

Only the packed numeric arrays are hand-encoded: everything else (field, options, metrics, timings) goes through
the generated messages, and a message is the concatenation of its records, so the two kinds of bytes join.
"""

import sys

import numpy as np
from google.protobuf.descriptor import FieldDescriptor

_U32, _U64 = np.uint32, np.uint64
_LITTLE_ENDIAN = sys.byteorder == "little"  # the fast encoder views uint32 values as their bytes
# _WHOLE_BYTES[size][n]: the low n bytes of a `size`-byte word.
_WHOLE_BYTES = {size: np.array([(1 << (8 * n)) - 1 for n in range(size + 1)], dtype=f"<u{size}") for size in (4, 8)}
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
    signed type take 10 bytes, sign-extended to 64 bits), as a uint8 array."""
    x = np.asarray(values).ravel()
    if x.size == 0:
        return np.empty(0, dtype=np.uint8)
    if x.dtype.kind == "i" and x.min() < 0:
        return _encode_long_varints(x.astype(np.int64).view(np.uint64))
    top = int(x.max())
    if top >= 1 << 28 or not _LITTLE_ENDIAN:
        return _encode_long_varints(x.astype(np.uint64))
    # Values below 2**28 take at most 4 groups of 7 bits. Spread the groups of each value into the bytes of one
    # uint32 (group k to byte k); byte k goes on the wire, with its continuation bit, when a later byte is not zero.
    # Both are found for all bytes at once: OR-ing the later bytes into each byte leaves at most 0x7F there, so
    # adding 0x7F to every byte carries into its 0x80 bit exactly when it was not zero, and never into the next
    # byte. Every step is a pass over a contiguous array (strided views of the bytes cost several times more).
    x = x.astype(_U32)
    width = max(1, (top.bit_length() + 6) // 7)
    groups = x & _U32(0x7F)
    scratch = np.empty_like(x)
    for k in range(1, width):
        np.left_shift(x, k, out=scratch)
        np.bitwise_and(scratch, _U32(0x7F << (8 * k)), out=scratch)
        np.bitwise_or(groups, scratch, out=groups)
    later = groups >> _U32(8)
    for k in range(2, width):
        np.right_shift(groups, _U32(8 * k), out=scratch)
        np.bitwise_or(later, scratch, out=later)
    np.add(later, _U32(0x7F7F7F7F), out=later)
    continues = np.bitwise_and(later, _U32(0x80808080), out=later)  # 0x80 in each byte that is not the last
    np.bitwise_or(groups, continues, out=groups)
    sent = np.left_shift(continues, _U32(1), out=continues)  # 0x01 in the byte after each one that goes on
    np.bitwise_or(sent, _U32(1), out=sent)  # and in byte 0 of every value
    return groups.view(np.uint8)[sent.view(np.bool_)]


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
    return groups[columns < lengths[:, None]]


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
    np.add(ends[:-1], 1, out=starts[1:])
    lengths = ends - starts
    lengths += 1
    longest = int(lengths.max())
    if longest <= 4:
        return _decode_window(b, starts, lengths, longest, "<u4").astype(dtype)
    if np.dtype(dtype).itemsize <= 4:  # the low 32 bits are all in the first 5 bytes
        return _decode_window(b, starts, np.minimum(lengths, 5), 5, "<u8").astype(dtype)
    return _decode_long(b, starts, lengths).astype(dtype)


def _decode_window(b, starts, lengths, width, window_type):
    """Varints of at most `width` bytes (`lengths` each): read the bytes from each start as one little-endian
    integer (a view of the bytes at every offset, gathered at the starts), keep its first `length` bytes and
    squeeze out the continuation bits."""
    word = np.dtype(window_type)
    padded = np.zeros(b.size + word.itemsize, dtype=np.uint8)
    padded[: b.size] = b
    windows = np.ndarray((b.size,), dtype=word, buffer=padded, strides=(1,))[starts]
    windows &= _WHOLE_BYTES[word.itemsize][lengths]
    one = word.type
    values = windows & one(0x7F)
    scratch = np.empty_like(windows)
    for k in range(1, width):
        np.right_shift(windows, one(k), out=scratch)
        np.bitwise_and(scratch, one(0x7F << (7 * k)), out=scratch)
        np.bitwise_or(values, scratch, out=values)
    return values


def _decode_long(b, starts, lengths):
    values = np.zeros(starts.size, dtype=np.uint64)
    for k in range(int(lengths.max())):
        longer = np.flatnonzero(lengths > k)
        values[longer] |= (b[starts[longer] + k] & 0x7F).astype(np.uint64) << _U64(7 * k)
    return values


# ---------------------------------------------------------------------------------------------------------------
# Records


def packed_chunks(field, values):
    """The record of repeated numeric `field` (a FieldDescriptor) holding `values`, packed, as a list of buffers
    to join ([] when empty): the payload stays a numpy array, so that joining copies it once."""
    if field.type in _FIXED_TYPES:
        payload = np.ascontiguousarray(values, dtype=_FIXED_TYPES[field.type]).ravel()
    else:
        payload = encode_varints(values)
    if payload.size == 0:
        return []
    return [encode_varint(field.number << 3 | _WIRE_LENGTH) + encode_varint(payload.nbytes), payload]


def message_chunks(field_number, chunks):
    """The record of a length-delimited field (a sub-message) whose payload is the buffers `chunks`."""
    length = sum(memoryview(chunk).nbytes for chunk in chunks)
    return [encode_varint(field_number << 3 | _WIRE_LENGTH) + encode_varint(length), *chunks]


def packed_record(field, values):
    """packed_chunks(field, values) joined into bytes."""
    return b"".join(packed_chunks(field, values))


def message_record(field_number, payload):
    """message_chunks for one payload, joined into bytes."""
    return b"".join(message_chunks(field_number, [payload]))


def read_varint(data, pos):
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


def skip_field(data, pos, wire_type):
    if wire_type == _WIRE_VARINT:
        return read_varint(data, pos)[1]
    if wire_type == _WIRE_FIXED64:
        return pos + 8
    if wire_type == _WIRE_FIXED32:
        return pos + 4
    if wire_type == _WIRE_LENGTH:
        length, pos = read_varint(data, pos)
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
        key, pos = read_varint(view, pos)
        number, wire_type = key >> 3, key & 7
        if number in packable and wire_type == _WIRE_LENGTH:
            length, pos = read_varint(view, pos)
            if pos + length > len(view):
                raise ValueError(f"field {packable[number].name} runs past the end of the message")
            chunks[number].append(view[pos : pos + length])
            pos += length
            continue
        pos = skip_field(view, pos, wire_type)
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
