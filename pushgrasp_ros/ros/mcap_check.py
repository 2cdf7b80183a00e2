"""Integrity of MCAP files: every record walked, every CRC checked, the summary present.

rosbags' reader goes by the summary's index and decodes whatever bytes the index
points at, so a file with bytes overwritten inside a chunk reads "fine" with
garbage in it.  :func:`check` walks the whole file instead (format:
https://mcap.dev/spec): each record's opcode and length must fit, each chunk's
records must fill it exactly, each message must name a known channel and lie in
its chunk's time range, the summary's chunk indexes must point at chunks, and
the message count must match the summary's statistics.  CRCs are checked where
the writer filled them in; rosbags' writer leaves them 0, so :func:`seal` fills
them into the files we write, which makes any overwritten byte detectable.

Plain Python (struct, zlib), no ROS.
"""

from __future__ import annotations

import mmap
import struct
import zlib
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"
HEADER, FOOTER, SCHEMA, CHANNEL, MESSAGE, CHUNK, MESSAGE_INDEX, CHUNK_INDEX = range(0x01, 0x09)
ATTACHMENT, ATTACHMENT_INDEX, STATISTICS, METADATA, METADATA_INDEX, SUMMARY_OFFSET, DATA_END = range(0x09, 0x10)
DATA_OPS = {HEADER, SCHEMA, CHANNEL, MESSAGE, CHUNK, MESSAGE_INDEX, ATTACHMENT, METADATA}
SUMMARY_OPS = {SCHEMA, CHANNEL, CHUNK_INDEX, ATTACHMENT_INDEX, STATISTICS, METADATA_INDEX, SUMMARY_OFFSET}
CHUNK_OPS = {SCHEMA, CHANNEL, MESSAGE}
FOOTER_LEN = 1 + 8 + 20  # opcode, length, summary_start, summary_offset_start, summary_crc


class McapDamage(ValueError):
    """The file is not a complete, intact MCAP file; the message says where and what."""


def _records(buf, start: int, end: int, allowed: set[int], where: str):
    """(opcode, offset, content start, content end) of each record in buf[start:end]; they must fill it."""
    pos = start
    while pos < end:
        if pos + 9 > end:
            raise McapDamage(f"{where}: a record header at byte {pos} runs past the end ({end})")
        op, n = buf[pos], struct.unpack_from("<Q", buf, pos + 1)[0]
        if pos + 9 + n > end:
            raise McapDamage(f"{where}: the record at byte {pos} (opcode 0x{op:02x}) claims {n} bytes, past the end ({end})")
        if op not in allowed and op < 0x80:
            raise McapDamage(f"{where}: unexpected record opcode 0x{op:02x} at byte {pos}")
        yield op, pos, pos + 9, pos + 9 + n
        pos += 9 + n


def _decompress(data: bytes, compression: str) -> bytes:
    if compression == "":
        return bytes(data)
    if compression == "zstd":
        try:
            from compression import zstd  # Python >= 3.14
        except ImportError:
            from backports import zstd
        return zstd.decompress(data)
    if compression == "lz4":
        import lz4.frame

        return lz4.frame.decompress(data)
    raise McapDamage(f"unknown chunk compression {compression!r}")


def _chunk_layout(buf, c: int):
    """Fields of the chunk record whose content starts at ``c``: (start, end, size, crc offset, crc, compression, data slice)."""
    start, end, size, crc = struct.unpack_from("<QQQI", buf, c)
    (clen,) = struct.unpack_from("<I", buf, c + 28)
    compression = bytes(buf[c + 32 : c + 32 + clen]).decode("ascii", "replace")
    (rlen,) = struct.unpack_from("<Q", buf, c + 32 + clen)
    data0 = c + 40 + clen
    return start, end, size, c + 24, crc, compression, (data0, data0 + rlen)


def _footer(buf, path: Path) -> tuple[int, int, int]:
    n = len(buf)
    if n < 2 * len(MAGIC) + FOOTER_LEN or bytes(buf[:8]) != MAGIC:
        raise McapDamage(f"{path}: not an MCAP file (no magic at the start)")
    if bytes(buf[n - 8 :]) != MAGIC:
        raise McapDamage(f"{path}: truncated (no MCAP magic at the end): the recording was not closed")
    f = n - 8 - FOOTER_LEN
    if buf[f] != FOOTER or struct.unpack_from("<Q", buf, f + 1)[0] != 20:
        raise McapDamage(f"{path}: no footer record before the closing magic")
    summary_start, _, summary_crc = struct.unpack_from("<QQI", buf, f + 9)
    if summary_start == 0:
        raise McapDamage(f"{path}: the summary section (index) is missing")
    if not 8 < summary_start <= f:
        raise McapDamage(f"{path}: the footer's summary offset {summary_start} lies outside the file")
    return f, summary_start, summary_crc


def check(path: str | Path) -> int:
    """Walk the whole file; returns its number of messages or raises McapDamage naming the problem."""
    path = Path(path)
    with path.open("rb") as fh, mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as buf:
        return _check(buf, path)


def _check(buf, path: Path) -> int:
    f, summary_start, summary_crc = _footer(buf, path)
    channels: set[int] = set()
    chunks: set[int] = set()
    messages = 0
    data_end = None
    for op, pos, c0, c1 in _records(buf, 8, summary_start, DATA_OPS | {DATA_END}, str(path)):
        if data_end is not None:
            raise McapDamage(f"{path}: a record (opcode 0x{op:02x}) at byte {pos} follows the data end")
        if op == DATA_END:
            data_end = pos
            (crc,) = struct.unpack_from("<I", buf, c0)
            if crc and zlib.crc32(buf[:pos]) != crc:
                raise McapDamage(f"{path}: data section CRC mismatch: bytes were changed")
        elif op == CHANNEL:
            channels.add(struct.unpack_from("<H", buf, c0)[0])
        elif op == MESSAGE:
            messages += _message(buf, c0, channels, (0, 2**64 - 1), path, pos)
        elif op == CHUNK:
            chunks.add(pos)
            messages += _chunk(buf, c0, c1, channels, path, pos)
    if data_end is None:
        raise McapDamage(f"{path}: no data end record before the summary at byte {summary_start}")
    if summary_crc and zlib.crc32(buf[summary_start : f + 1 + 8 + 16]) != summary_crc:
        raise McapDamage(f"{path}: summary CRC mismatch: the index was changed")
    for op, _, c0, _ in _records(buf, summary_start, f, SUMMARY_OPS, f"{path} (summary)"):
        if op == CHUNK_INDEX:
            (offset,) = struct.unpack_from("<Q", buf, c0 + 16)
            if offset not in chunks:
                raise McapDamage(f"{path}: the index names a chunk at byte {offset}, where there is none")
        elif op == STATISTICS:
            (count,) = struct.unpack_from("<Q", buf, c0)
            if count != messages:
                raise McapDamage(f"{path}: the summary counts {count} messages, the file holds {messages}")
    return messages


def _message(buf, c0: int, channels: set[int], span: tuple[int, int], path: Path, pos: int) -> int:
    channel, _, log_time = struct.unpack_from("<HIQ", buf, c0)
    if channel not in channels:
        raise McapDamage(f"{path}: the message at byte {pos} names channel {channel}, which is not defined")
    if not span[0] <= log_time <= span[1]:
        raise McapDamage(f"{path}: the message at byte {pos} has a time outside its chunk's range")
    return 1


def _chunk(buf, c0: int, c1: int, channels: set[int], path: Path, pos: int) -> int:
    try:
        start, end, size, _, crc, compression, (d0, d1) = _chunk_layout(buf, c0)
    except struct.error:
        raise McapDamage(f"{path}: the chunk at byte {pos} is cut short") from None
    if d1 != c1:
        raise McapDamage(f"{path}: the chunk at byte {pos} has inconsistent lengths")
    try:
        data = _decompress(buf[d0:d1], compression)
    except McapDamage:
        raise
    except Exception as exc:  # noqa: BLE001 - each codec raises its own error type
        raise McapDamage(f"{path}: the chunk at byte {pos} does not decompress ({compression}): {exc}") from None
    if len(data) != size:
        raise McapDamage(f"{path}: the chunk at byte {pos} holds {len(data)} bytes, its header says {size}")
    if crc and zlib.crc32(data) != crc:
        raise McapDamage(f"{path}: CRC mismatch in the chunk at byte {pos}: bytes were changed")
    n = 0
    where = f"{path} (chunk at byte {pos})"
    for op, p, r0, _ in _records(data, 0, len(data), CHUNK_OPS, where):
        if op == CHANNEL:
            channels.add(struct.unpack_from("<H", data, r0)[0])
        elif op == MESSAGE:
            n += _message(data, r0, channels, (start, end), path, pos + p)
    return n


def seal(path: str | Path) -> None:
    """Fill in the chunk, data-section and summary CRCs of an MCAP file (compressed chunks too), in place."""
    path = Path(path)
    with path.open("r+b") as fh, mmap.mmap(fh.fileno(), 0) as buf:
        f, summary_start, _ = _footer(buf, path)
        for op, pos, c0, _ in _records(buf, 8, summary_start, DATA_OPS | {DATA_END}, str(path)):
            if op == CHUNK:
                _, _, _, crc_at, _, compression, (d0, d1) = _chunk_layout(buf, c0)
                struct.pack_into("<I", buf, crc_at, zlib.crc32(_decompress(buf[d0:d1], compression)))
            elif op == DATA_END:
                struct.pack_into("<I", buf, c0, zlib.crc32(buf[:pos]))
        struct.pack_into("<I", buf, f + 9 + 16, zlib.crc32(buf[summary_start : f + 1 + 8 + 16]))
        buf.flush()
