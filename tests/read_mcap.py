#!/usr/bin/env python3
"""Reads an MCAP recording of nao-cpg with the Python `mcap` package, independently of the Rust
writer, and prints what it found as one JSON object on stdout.

    read_mcap.py FILE.mcap

Checks, failing with exit status 1 and a message on stderr:
  - every CRC the file carries, and that it carries them (non-zero): each chunk's uncompressed
    CRC (mcap's StreamReader with validate_crcs), the data section CRC (likewise) and the summary
    CRC (computed here from the bytes, as the MCAP specification defines it);
  - that the summary (statistics, chunk indexes) reads with mcap's SeekingReader and agrees
    with the messages read sequentially;
  - that /tf and /scene decode as protobuf with the schemas in the file (mcap-protobuf-support
    builds the message classes from the schemas' FileDescriptorSets) and every JSON topic parses;
  - per /tf message: no frame twice, the transforms' timestamps equal to the log time; the same
    frames in every message; log times that never go back.

The caller compares the facts printed (schemas, topics, counts, frames) with what it expects.
Exit status 3 if `mcap` or `mcap_protobuf` cannot be imported.
"""

import json
import sys
import zlib
from collections import Counter

try:
    from mcap.reader import make_reader
    from mcap.records import Channel, Chunk, DataEnd, Footer, Header, Message, Schema
    from mcap.stream_reader import StreamReader, breakup_chunk
    from mcap_protobuf.decoder import DecoderFactory
except ImportError as e:  # pragma: no cover - reported to the caller
    print(f"read_mcap.py: cannot import the mcap reader: {e}", file=sys.stderr)
    sys.exit(3)

MAGIC = b"\x89MCAP0\r\n"
FOOTER_LEN = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, crc


class Invalid(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Invalid(message)


def summary_crc(data: bytes) -> dict:
    """The footer's summary CRC: CRC-32 of the summary section up to the CRC field itself."""
    check(data.startswith(MAGIC) and data.endswith(MAGIC), "no MCAP magic at both ends")
    footer_at = len(data) - len(MAGIC) - FOOTER_LEN
    check(data[footer_at] == 0x02, "the record before the closing magic is not a footer")
    summary_start = int.from_bytes(data[footer_at + 9 : footer_at + 17], "little")
    stored = int.from_bytes(data[footer_at + 25 : footer_at + 29], "little")
    check(summary_start != 0, "the file has no summary section")
    check(stored != 0, "the footer carries no summary CRC")
    computed = zlib.crc32(data[summary_start : footer_at + 25])
    check(computed == stored, f"summary CRC {computed:#010x} != stored {stored:#010x}")
    return {"summary_start": summary_start, "summary_crc": stored}


def read(path: str) -> dict:
    with open(path, "rb") as f:
        data = f.read()
    out = {"bytes": len(data), "crc": summary_crc(data)}

    schemas, channels = {}, {}
    messages = []  # (channel id, log_time, publish_time, data), in file order
    chunks, compressions = 0, Counter()
    header = None
    data_end = None
    with open(path, "rb") as f:
        for record in StreamReader(f, emit_chunks=True, validate_crcs=True).records:
            inner = [record]
            if isinstance(record, Chunk):
                chunks += 1
                compressions[record.compression] += 1
                check(record.uncompressed_crc != 0, f"chunk {chunks} carries no CRC")
                inner = breakup_chunk(record, validate_crc=True)
            for r in inner:
                if isinstance(r, Header):
                    header = r
                elif isinstance(r, Schema):
                    schemas[r.id] = r
                elif isinstance(r, Channel):
                    channels[r.id] = r
                elif isinstance(r, Message):
                    messages.append((r.channel_id, r.log_time, r.publish_time, r.data))
                elif isinstance(r, DataEnd):
                    data_end = r
                elif isinstance(r, Footer):
                    pass
    check(header is not None, "no header")
    check(data_end is not None, "no data end record")
    check(data_end.data_section_crc != 0, "the data end record carries no CRC")
    out["crc"]["data_section_crc"] = data_end.data_section_crc
    out["crc"]["chunks_checked"] = chunks
    out["header"] = {"profile": header.profile, "library": header.library}
    out["chunk_compression"] = dict(compressions)

    # The summary, through the seeking reader.
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        check(summary is not None, "the seeking reader finds no summary")
        stats = summary.statistics
        check(stats is not None, "the summary has no statistics")
        check(
            stats.message_count == len(messages),
            f"statistics count {stats.message_count} messages, the file holds {len(messages)}",
        )
        check(len(summary.chunk_indexes) == chunks, "a chunk index per chunk")
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        seeked = sum(1 for _ in reader.iter_messages())
        check(seeked == len(messages), f"the seeking reader reads {seeked} messages")
    out["statistics"] = {
        "message_count": stats.message_count,
        "schema_count": stats.schema_count,
        "channel_count": stats.channel_count,
        "chunk_count": stats.chunk_count,
        "message_start_time": stats.message_start_time,
        "message_end_time": stats.message_end_time,
    }
    out["metadata"] = metadata
    out["schemas"] = [
        {"name": s.name, "encoding": s.encoding, "bytes": len(s.data)} for s in schemas.values()
    ]

    counts = Counter(channel_id for channel_id, *_ in messages)
    topics = {}
    for c in channels.values():
        schema = schemas.get(c.schema_id)
        check(schema is not None, f"channel {c.topic} names an unknown schema {c.schema_id}")
        topics[c.topic] = {
            "schema": schema.name,
            "schema_encoding": schema.encoding,
            "message_encoding": c.message_encoding,
            "messages": counts.get(c.id, 0),
        }
    out["topics"] = topics

    factory = DecoderFactory()
    decoders = {}
    for c in channels.values():
        if c.message_encoding == "protobuf":
            decoder = factory.decoder_for(c.message_encoding, schemas[c.schema_id])
            check(decoder is not None, f"no protobuf decoder for {c.topic}")
            decoders[c.id] = decoder

    tf = {"messages": 0, "transforms_per_message": Counter()}
    frames, parents = None, None
    last_tf_time = -1
    scene_entities = []
    resets = Counter()
    json_checked = 0
    for channel_id, log_time, publish_time, payload in messages:
        channel = channels[channel_id]
        check(publish_time == log_time, f"{channel.topic}: publish time != log time")
        if channel.topic == "/tf":
            msg = decoders[channel_id](payload)
            tf["messages"] += 1
            tf["transforms_per_message"][len(msg.transforms)] += 1
            children = [t.child_frame_id for t in msg.transforms]
            check(len(set(children)) == len(children), f"/tf at {log_time} ns repeats a frame")
            for t in msg.transforms:
                stamp = t.timestamp.seconds * 1_000_000_000 + t.timestamp.nanos
                check(stamp == log_time, f"/tf frame {t.child_frame_id}: stamp {stamp} != {log_time}")
                q = t.rotation  # unit, to f32 precision (the poses are f32)
                norm = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w
                check(abs(norm - 1.0) < 1e-5, f"/tf frame {t.child_frame_id}: |q|^2 = {norm}")
            these = {t.child_frame_id: t.parent_frame_id for t in msg.transforms}
            if frames is None:
                frames, parents = sorted(these), these
            check(these == parents, f"/tf at {log_time} ns has other frames than the first")
            check(log_time > last_tf_time, f"/tf at {log_time} ns is not after {last_tf_time}")
            last_tf_time = log_time
        elif channel.topic == "/scene":
            msg = decoders[channel_id](payload)
            scene_entities.extend(
                {
                    "id": e.id,
                    "frame_id": e.frame_id,
                    "frame_locked": e.frame_locked,
                    "cubes": len(e.cubes),
                    "spheres": len(e.spheres),
                    "cylinders": len(e.cylinders),
                    "triangles": len(e.triangles),
                }
                for e in msg.entities
            )
        elif channel.message_encoding == "json":
            value = json.loads(payload)
            check(isinstance(value, dict), f"{channel.topic}: not a JSON object")
            stamp = value.get("timestamp", {})
            ns = stamp.get("sec", -1) * 1_000_000_000 + stamp.get("nsec", -1)
            check(ns == log_time, f"{channel.topic}: timestamp {ns} != log time {log_time}")
            if channel.topic == "/cpg/phase_reset":
                resets[value["event"]] += 1
            json_checked += 1
        else:
            raise Invalid(f"{channel.topic}: unexpected message encoding {channel.message_encoding}")

    tf["transforms_per_message"] = {str(k): v for k, v in tf["transforms_per_message"].items()}
    tf["child_frames"] = frames or []
    tf["parents"] = parents or {}
    out["tf"] = tf
    out["scene"] = {"entities": scene_entities}
    out["phase_reset_events"] = dict(resets)
    out["json_messages_checked"] = json_checked
    return out


def main() -> int:
    if len(sys.argv) != 2:
        print("usage: read_mcap.py FILE.mcap", file=sys.stderr)
        return 2
    try:
        print(json.dumps(read(sys.argv[1]), sort_keys=True))
    except Exception as e:  # Invalid, mcap's CRC and format errors, a corrupt zstd frame...
        print(f"read_mcap.py: {sys.argv[1]}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
