//! A recording read back with the `mcap` reader has the Foxglove schemas, every topic, exactly
//! one transform per link per recorded step, and its messages in time order.

mod common;

use std::collections::{BTreeSet, HashMap};

use foxglove::messages::FrameTransforms;
use nao_record::TOPICS;
use prost::Message as _;

#[test]
fn recording_reads_back_with_schemas_topics_and_one_transform_per_link_per_step() {
    let model = nao_sim::nao::model().unwrap();
    let config = common::config(1.5);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let (stats, steps) = common::record(&path, &model, &config, 1, &mut |_| {});
    assert_eq!(stats.steps, steps);
    assert!(steps >= 99, "the walk stopped early: {steps} steps");

    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(stats.bytes, bytes.len() as u64);

    // The summary: schemas by name and encoding, the channels, zstd chunks.
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let schemas: HashMap<&str, &str> = summary
        .schemas
        .values()
        .map(|s| (s.name.as_str(), s.encoding.as_str()))
        .collect();
    assert_eq!(schemas.get("foxglove.FrameTransforms"), Some(&"protobuf"));
    assert_eq!(schemas.get("foxglove.SceneUpdate"), Some(&"protobuf"));
    let topics: BTreeSet<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    assert_eq!(topics, TOPICS.into_iter().collect());
    assert!(!summary.chunk_indexes.is_empty());
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd")
    );
    let statistics = summary.stats.expect("statistics");
    assert_eq!(statistics.message_count, stats.messages);

    // The messages (the stream checks every chunk's CRC).
    let links: BTreeSet<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
    let root = model.links[model.root].name.as_str();
    let mut per_topic: HashMap<String, u64> = HashMap::new();
    let mut last_time = 0;
    let mut tf_times = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        assert!(
            message.log_time >= last_time,
            "time went back at {}",
            message.log_time
        );
        last_time = message.log_time;
        *per_topic.entry(message.channel.topic.clone()).or_default() += 1;
        if message.channel.topic == "/tf" {
            let tf = FrameTransforms::decode(&message.data[..]).unwrap();
            assert_eq!(tf.transforms.len(), model.links.len());
            let children: BTreeSet<&str> = tf
                .transforms
                .iter()
                .map(|t| t.child_frame_id.as_str())
                .collect();
            assert_eq!(children, links, "one transform per link");
            for t in &tf.transforms {
                let expected_parent = if t.child_frame_id == root {
                    "world"
                } else {
                    ""
                };
                if !expected_parent.is_empty() {
                    assert_eq!(t.parent_frame_id, expected_parent);
                } else {
                    assert!(links.contains(t.parent_frame_id.as_str()));
                }
                let ts = t.timestamp.unwrap();
                let ns = u64::from(ts.sec()) * 1_000_000_000 + u64::from(ts.nsec());
                assert_eq!(ns, message.log_time);
            }
            tf_times.push(message.log_time);
        } else if message.channel.message_encoding == "json" {
            let v: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
            assert!(v["timestamp"]["sec"].is_u64(), "{}", message.channel.topic);
        }
    }
    assert_eq!(per_topic["/tf"], steps);
    assert!(tf_times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(per_topic["/scene"], 1);
    for topic in [
        "/joints/angles",
        "/joints/targets",
        "/cpg/outputs",
        "/fsr",
        "/imu",
        // The walk is closed loop: pose control reports every step.
        "/cpg/pose",
    ] {
        assert_eq!(per_topic[topic], steps, "{topic}");
    }
    assert_eq!(per_topic.values().sum::<u64>(), stats.messages);
}
