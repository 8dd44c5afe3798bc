#!/usr/bin/env python3
"""A Foxglove WebSocket client (the Python `websockets` package) for the tests of
`nao-cpg walk --live` and `evolve --live`, independent of the Rust server. It speaks the
subprotocol `foxglove.sdk.v1`: the Foxglove SDK's server (0.30) accepts it and no other older
name (`foxglove.websocket.v1`, the same protocol under its former name, gets HTTP 400); v1.1
would advertise schemas by reference instead of inline.

    live_client.py URL [--topic T]... [--leave-after S] [--stall] [--timeout S] [--mcap FILE]

Connects to URL, reads the server's advertisement, subscribes to the topics asked for (all
advertised ones without --topic) and reads until the server closes the connection, or for
--leave-after seconds (then it disconnects). With --stall it subscribes and then reads
nothing until it leaves: a client that cannot keep up.

Every message received is decoded with the schema its channel advertised: protobuf channels
with the message class built from the advertised FileDescriptorSet (google.protobuf), JSON
channels parsed and checked against the advertised JSON schema (every property present, of
its type). Log times must never go back on a topic; a JSON message's `timestamp` must equal its
log time. With --mcap FILE (a recording of the same walk, complete once the server closes),
every message received must be byte for byte the file's message of that topic and log time
(/scene: the file's scene).

Prints one JSON object on stdout with what it found; exits 1 with a message on stderr if
anything fails to decode or check, 3 if `websockets` or `google.protobuf` cannot be imported.
"""

import argparse
import base64
import json
import struct
import sys
import time

try:
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
    from websockets.exceptions import ConnectionClosed
    from websockets.sync.client import connect
except ImportError as e:  # pragma: no cover - reported to the caller
    print(f"live_client.py: cannot import a dependency: {e}", file=sys.stderr)
    sys.exit(3)

SUBPROTOCOL = "foxglove.sdk.v1"
MESSAGE_DATA = 0x01


class Invalid(Exception):
    pass


def protobuf_class(schema_name, schema_b64):
    """The message class of `schema_name` from a base64 FileDescriptorSet."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(schema_b64))
    pool = descriptor_pool.DescriptorPool()
    pending = list(fds.file)
    added = set()
    while pending:
        ready = [f for f in pending if all(d in added for d in f.dependency)]
        if not ready:
            raise Invalid(f"{schema_name}: the descriptor set's dependencies do not resolve")
        for f in ready:
            pool.Add(f)
            added.add(f.name)
            pending.remove(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema_name))


def check_json(value, schema, where):
    """Checks `value` against the subset of JSON Schema the server's schemas use."""
    types = schema.get("type")
    if types is not None:
        types = types if isinstance(types, list) else [types]
        ok = {
            "object": lambda v: isinstance(v, dict),
            "array": lambda v: isinstance(v, list),
            "string": lambda v: isinstance(v, str),
            "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
            "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
            "boolean": lambda v: isinstance(v, bool),
            "null": lambda v: v is None,
        }
        if not any(ok[t](value) for t in types):
            raise Invalid(f"{where}: {value!r} is not of type {types}")
    if "enum" in schema and value not in schema["enum"]:
        raise Invalid(f"{where}: {value!r} is not one of {schema['enum']}")
    if isinstance(value, dict):
        for key, sub in schema.get("properties", {}).items():
            if key not in value:
                raise Invalid(f"{where}: no property {key!r}")
            check_json(value[key], sub, f"{where}.{key}")
    if isinstance(value, list):
        if "minItems" in schema and len(value) < schema["minItems"]:
            raise Invalid(f"{where}: fewer than {schema['minItems']} items")
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            raise Invalid(f"{where}: more than {schema['maxItems']} items")
        for i, item in enumerate(value):
            check_json(item, schema.get("items", {}), f"{where}[{i}]")


class Channel:
    def __init__(self, ad):
        self.topic = ad["topic"]
        self.encoding = ad["encoding"]
        self.schema_name = ad["schemaName"]
        self.schema_encoding = ad.get("schemaEncoding")
        if self.encoding == "protobuf":
            if self.schema_encoding != "protobuf":
                raise Invalid(f"{self.topic}: protobuf messages with a {self.schema_encoding} schema")
            self.cls = protobuf_class(self.schema_name, ad["schema"])
        elif self.encoding == "json":
            if self.schema_encoding != "jsonschema":
                raise Invalid(f"{self.topic}: JSON messages with a {self.schema_encoding} schema")
            self.schema = json.loads(ad["schema"])
        else:
            raise Invalid(f"{self.topic}: unknown message encoding {self.encoding}")

    def decode(self, payload, log_time):
        if self.encoding == "protobuf":
            return self.cls.FromString(payload)
        value = json.loads(payload)
        check_json(value, self.schema, self.topic)
        stamp = value.get("timestamp")
        if stamp is not None and stamp["sec"] * 10**9 + stamp["nsec"] != log_time:
            raise Invalid(f"{self.topic}: timestamp {stamp} is not the log time {log_time}")
        return value


def run(args):
    found = {
        "advertised": {},
        "counts": {},
        "first_ns": {},
        "last_ns": {},
        "last": {},
        "closed_by_server": False,
    }
    received = []  # (topic, log_time, payload) for --mcap
    with connect(args.url, subprotocols=[SUBPROTOCOL], open_timeout=10, close_timeout=1, max_size=None) as ws:
        if ws.subprotocol != SUBPROTOCOL:
            raise Invalid(f"the server chose subprotocol {ws.subprotocol!r}")
        channels = {}
        deadline = time.monotonic() + args.timeout
        # The advertisement comes first; wait until it names every topic asked for.
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise Invalid(f"no advertisement of {args.topic} within {args.timeout} s")
            msg = ws.recv(timeout=left)
            if isinstance(msg, bytes):
                continue
            op = json.loads(msg)
            if op.get("op") == "advertise":
                for ad in op["channels"]:
                    channels[ad["id"]] = Channel(ad)
                    found["advertised"][ad["topic"]] = {
                        "schemaName": ad["schemaName"],
                        "encoding": ad["encoding"],
                        "schemaEncoding": ad.get("schemaEncoding"),
                    }
            topics = {c.topic for c in channels.values()}
            if channels and all(t in topics for t in args.topic):
                break
        wanted = args.topic or sorted(topics)
        subs = {}
        for sid, (cid, ch) in enumerate(sorted(channels.items()), start=1):
            if ch.topic in wanted:
                subs[sid] = (cid, ch)
        ws.send(json.dumps({
            "op": "subscribe",
            "subscriptions": [{"id": sid, "channelId": cid} for sid, (cid, _) in subs.items()],
        }))
        subs = {sid: ch for sid, (_, ch) in subs.items()}
        found["subscribed"] = sorted(ch.topic for ch in subs.values())
        leave_at = time.monotonic() + args.leave_after if args.leave_after else None
        if args.stall:
            time.sleep(args.leave_after or args.timeout)
            return found, received
        while True:
            left = (leave_at or deadline) - time.monotonic()
            if left <= 0:
                if leave_at is None:
                    raise Invalid(f"the server did not close within {args.timeout} s")
                break
            try:
                msg = ws.recv(timeout=left)
            except TimeoutError:
                continue
            except ConnectionClosed:
                found["closed_by_server"] = True
                break
            if not isinstance(msg, bytes) or msg[0] != MESSAGE_DATA:
                continue
            sid, log_time = struct.unpack_from("<IQ", msg, 1)
            payload = msg[13:]
            ch = subs.get(sid)
            if ch is None:
                raise Invalid(f"a message for unknown subscription {sid}")
            decoded = ch.decode(payload, log_time)
            t = ch.topic
            if log_time < found["last_ns"].get(t, 0):
                raise Invalid(f"{t}: log time went back from {found['last_ns'][t]} to {log_time}")
            found["counts"][t] = found["counts"].get(t, 0) + 1
            found["first_ns"].setdefault(t, log_time)
            found["last_ns"][t] = log_time
            if t == "/tf":
                frames = [tr.child_frame_id for tr in decoded.transforms]
                found["tf_frames"] = sorted(frames)
                for tr in decoded.transforms:
                    if tr.timestamp.seconds * 10**9 + tr.timestamp.nanos != log_time:
                        raise Invalid("/tf: a transform's timestamp is not the log time")
            elif t == "/scene":
                found["scene_entities"] = len(decoded.entities)
            elif ch.encoding == "json":
                found["last"][t] = decoded
            if args.mcap:
                received.append((t, log_time, payload))
    return found, received


def compare_with_mcap(path, received):
    """Counts the messages received that the recording has byte for byte; raises on any other."""
    from mcap.reader import make_reader

    recorded = {}
    with open(path, "rb") as f:
        for _schema, channel, message in make_reader(f).iter_messages():
            key = (channel.topic, 0 if channel.topic == "/scene" else message.log_time)
            recorded.setdefault(key, []).append(bytes(message.data))
    for topic, log_time, payload in received:
        key = (topic, 0 if topic == "/scene" else log_time)
        if payload not in recorded.get(key, []):
            raise Invalid(f"{topic} at {log_time}: not the recording's message")
    return len(received)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("url")
    p.add_argument("--topic", action="append", default=[])
    p.add_argument("--leave-after", type=float, default=None)
    p.add_argument("--stall", action="store_true")
    p.add_argument("--timeout", type=float, default=60.0)
    p.add_argument("--mcap")
    args = p.parse_args()
    try:
        found, received = run(args)
        if args.mcap:
            found["mcap_matched"] = compare_with_mcap(args.mcap, received)
    except Invalid as e:
        print(f"live_client.py: {e}", file=sys.stderr)
        sys.exit(1)
    print(json.dumps(found))


if __name__ == "__main__":
    main()
