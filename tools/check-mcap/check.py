"""Checks a padsim run log with the Python readers: the `mcap` package (its summary, its
indexed message iterator, and its non-seeking stream reader), CDR decoded by the
`mcap-ros2-support` decoder built from the ros2msg schema, and every JSON message validated
against its own JSON Schema (`jsonschema`). With --values FILE (padsim run --log-values), every
CDR message must decode to exactly the values padsim logged.

usage: python3 check.py RUN.mcap [--values RUN.values.jsonl]
Exit 0 and one line "ok", or the problems found and exit 1.
"""

import json
import math
import sys

import jsonschema
from mcap.decoder import DecoderFactory as McapDecoderFactory
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap.records import Message
from mcap_ros2.decoder import DecoderFactory


class JsonDecoderFactory(McapDecoderFactory):
    """JSON messages decoded as JSON."""

    def decoder_for(self, message_encoding, schema):
        if message_encoding == "json":
            return json.loads
        return None


def main() -> int:
    args = sys.argv[1:]
    if not args:
        print(__doc__, file=sys.stderr)
        return 2
    path = args[0]
    values_file = args[args.index("--values") + 1] if "--values" in args else None
    problems = []

    def fail(msg):
        if len(problems) < 50:
            problems.append(msg)

    logged = {}
    if values_file:
        with open(values_file, encoding="utf-8") as f:
            for line in f:
                if line.strip():
                    v = json.loads(line)
                    logged[(v["topic"], v["log_time"])] = v["values"]

    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory(), JsonDecoderFactory()])
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            fail("no summary with statistics")
            summary_ok = False
        else:
            summary_ok = True
        validators = {}
        if summary_ok:
            if not summary.chunk_indexes:
                fail("no chunk index")
            for ci in summary.chunk_indexes:
                if ci.compression != "zstd":
                    fail(f"chunk at {ci.chunk_start_offset}: compression {ci.compression}")
            for cid, ch in summary.channels.items():
                schema = summary.schemas.get(ch.schema_id)
                if schema is None:
                    fail(f"{ch.topic}: no schema")
                    continue
                pair = (ch.message_encoding, schema.encoding)
                if pair not in (("cdr", "ros2msg"), ("json", "jsonschema")):
                    fail(f"{ch.topic}: message encoding {pair[0]} with a {pair[1]} schema")
                if schema.encoding == "jsonschema":
                    js = json.loads(schema.data)
                    if "$ref" in schema.data.decode():
                        fail(f"{ch.topic}: schema {schema.name} has a $ref")
                    if js.get("title") != schema.name:
                        fail(f"{ch.topic}: schema title {js.get('title')} != name {schema.name}")
                    validators[cid] = jsonschema.Draft7Validator(js)
        counts = {}
        total = 0
        matched = 0
        last = -1
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=True):
            total += 1
            counts[channel.id] = counts.get(channel.id, 0) + 1
            t = message.log_time
            if t < last:
                fail(f"{channel.topic}: log time {t} after {last}")
            last = t
            if t != message.publish_time:
                fail(f"{channel.topic}: log time {t} != publish time {message.publish_time}")
            if channel.message_encoding == "cdr":
                stamp = decoded.timestamp.sec * 1_000_000_000 + decoded.timestamp.nanosec
                if stamp != t:
                    fail(f"{channel.topic} at {t}: stamp {stamp}")
                names = [n for n in decoded.__slots__ if n != "timestamp"]
                values = [getattr(decoded, n) for n in names]
                for n, x in zip(names, values):
                    if not (isinstance(x, float) and math.isfinite(x)):
                        fail(f"{channel.topic}.{n} at {t}: {x!r}")
                if values_file:
                    want = logged.pop((channel.topic, t), None)
                    if want is None:
                        fail(f"{channel.topic} {t}: not among the logged values")
                    else:
                        matched += 1
                        for n, x, w in zip(names, values, want):
                            if x != w or math.copysign(1, x) != math.copysign(1, w):
                                fail(f"{channel.topic}.{n} at {t}: read {x!r}, logged {w!r}")
            else:
                msg = decoded
                v = validators.get(channel.id)
                if v is not None:
                    for e in v.iter_errors(msg):
                        fail(f"{channel.topic} at {t}: {e.message}")
                        break
                stamps = (
                    [e["timestamp"] for e in msg["entities"]]
                    if schema.name == "foxglove.SceneUpdate"
                    else [msg["timestamp"]]
                )
                for s in stamps:
                    if s["sec"] * 1_000_000_000 + s["nsec"] != t:
                        fail(f"{channel.topic} at {t}: stamp {s}")
        if values_file and logged:
            fail(f"{len(logged)} logged values have no message, e.g. {next(iter(logged))}")
        if summary_ok:
            st = summary.statistics
            if st.message_count != total:
                fail(f"statistics: {st.message_count} messages, read {total}")
            if st.channel_count != len(summary.channels):
                fail(f"statistics: {st.channel_count} channels, summary has {len(summary.channels)}")
            for cid, n in st.channel_message_counts.items():
                if counts.get(cid, 0) != n:
                    fail(f"channel {cid}: statistics {n}, read {counts.get(cid, 0)}")

    # The stream reader, which does not seek: the same messages, in file order per channel.
    with open(path, "rb") as f:
        streamed = 0
        per_channel = {}
        for record in StreamReader(f, skip_magic=False).records:
            if isinstance(record, Message):
                streamed += 1
                if record.log_time < per_channel.get(record.channel_id, -1):
                    fail(f"channel {record.channel_id}: log times go back in file order")
                per_channel[record.channel_id] = record.log_time
        if streamed != total:
            fail(f"stream reader: {streamed} messages, indexed reader {total}")

    if problems:
        for p in problems:
            print(f"check-mcap (python): {path}: {p}", file=sys.stderr)
        return 1
    what = f", {matched} CDR messages equal to the logged values" if values_file else ""
    print(f"check-mcap (python): {path}: ok: {total} messages on {len(counts)} channels{what}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
