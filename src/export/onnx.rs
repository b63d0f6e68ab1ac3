//! A network policy as an ONNX model (opset [`OPSET`]) that onnxruntime, onnxruntime-web and the
//! robot stacks that load ONNX run as is: input `observation` `[batch, obs]`, then one `Gemm`
//! per layer with the hidden activation, then the head inside the graph, SAC's
//! `low + (tanh(clip(mean)) + 1) / 2 · (high − low)` as output `action`, or DQN's `q_values` and
//! their `ArgMax` as `action` (int64). Our learners read raw observations, so the graph holds
//! no normalisation: there is none to reproduce.
//!
//! The messages are the few of `onnx.proto` the model needs, declared with prost's derive (field
//! numbers as in `onnx.proto`), so no protoc runs at build time.

use prost::Message;

use crate::export::neural::{Head, NeuralPolicy};
use crate::nn::activation::Activation;

/// The operator set the graph uses (`Clip` with tensor bounds needs 11, `ArgMax`'s
/// `select_last_index` 12; 17 is what onnxruntime of the last years all load).
pub const OPSET: i64 = 17;
/// The IR version that goes with [`OPSET`].
const IR_VERSION: i64 = 8;
/// `TensorProto.DataType.FLOAT`.
const FLOAT: i32 = 1;
/// `TensorProto.DataType.INT64`.
const INT64: i32 = 7;
/// `AttributeProto.AttributeType.INT`.
const ATTRIBUTE_INT: i32 = 2;

#[derive(Clone, PartialEq, Message)]
struct ModelProto {
    #[prost(int64, tag = "1")]
    ir_version: i64,
    #[prost(string, tag = "2")]
    producer_name: String,
    #[prost(string, tag = "3")]
    producer_version: String,
    #[prost(string, tag = "6")]
    doc_string: String,
    #[prost(message, optional, tag = "7")]
    graph: Option<GraphProto>,
    #[prost(message, repeated, tag = "8")]
    opset_import: Vec<OperatorSetIdProto>,
}

#[derive(Clone, PartialEq, Message)]
struct OperatorSetIdProto {
    #[prost(string, tag = "1")]
    domain: String,
    #[prost(int64, tag = "2")]
    version: i64,
}

#[derive(Clone, PartialEq, Message)]
struct GraphProto {
    #[prost(message, repeated, tag = "1")]
    node: Vec<NodeProto>,
    #[prost(string, tag = "2")]
    name: String,
    #[prost(message, repeated, tag = "5")]
    initializer: Vec<TensorProto>,
    #[prost(string, tag = "10")]
    doc_string: String,
    #[prost(message, repeated, tag = "11")]
    input: Vec<ValueInfoProto>,
    #[prost(message, repeated, tag = "12")]
    output: Vec<ValueInfoProto>,
}

#[derive(Clone, PartialEq, Message)]
struct NodeProto {
    #[prost(string, repeated, tag = "1")]
    input: Vec<String>,
    #[prost(string, repeated, tag = "2")]
    output: Vec<String>,
    #[prost(string, tag = "3")]
    name: String,
    #[prost(string, tag = "4")]
    op_type: String,
    #[prost(message, repeated, tag = "5")]
    attribute: Vec<AttributeProto>,
}

#[derive(Clone, PartialEq, Message)]
struct AttributeProto {
    #[prost(string, tag = "1")]
    name: String,
    #[prost(int64, tag = "3")]
    i: i64,
    #[prost(int32, tag = "20")]
    r#type: i32,
}

#[derive(Clone, PartialEq, Message)]
struct TensorProto {
    #[prost(int64, repeated, tag = "1")]
    dims: Vec<i64>,
    #[prost(int32, tag = "2")]
    data_type: i32,
    #[prost(float, repeated, tag = "4")]
    float_data: Vec<f32>,
    #[prost(string, tag = "8")]
    name: String,
}

#[derive(Clone, PartialEq, Message)]
struct ValueInfoProto {
    #[prost(string, tag = "1")]
    name: String,
    #[prost(message, optional, tag = "2")]
    r#type: Option<TypeProto>,
}

/// `TypeProto` with its `tensor_type` alternative only.
#[derive(Clone, PartialEq, Message)]
struct TypeProto {
    #[prost(message, optional, tag = "1")]
    tensor_type: Option<TensorType>,
}

/// `TypeProto.Tensor`.
#[derive(Clone, PartialEq, Message)]
struct TensorType {
    #[prost(int32, tag = "1")]
    elem_type: i32,
    #[prost(message, optional, tag = "2")]
    shape: Option<TensorShapeProto>,
}

#[derive(Clone, PartialEq, Message)]
struct TensorShapeProto {
    #[prost(message, repeated, tag = "1")]
    dim: Vec<Dimension>,
}

/// `TensorShapeProto.Dimension`: a size, or (size 0, left out on the wire) a named one.
#[derive(Clone, PartialEq, Message)]
struct Dimension {
    #[prost(int64, tag = "1")]
    dim_value: i64,
    #[prost(string, tag = "2")]
    dim_param: String,
}

/// The graph being built: its nodes (named by op and position) and initializers.
#[derive(Default)]
struct Builder {
    nodes: Vec<NodeProto>,
    initializers: Vec<TensorProto>,
}

impl Builder {
    fn constant(&mut self, name: &str, dims: &[usize], values: &[f32]) -> String {
        self.initializers.push(TensorProto {
            dims: dims.iter().map(|&d| d as i64).collect(),
            data_type: FLOAT,
            float_data: values.to_vec(),
            name: name.into(),
        });
        name.into()
    }

    fn node(&mut self, op: &str, inputs: &[&str], output: &str) -> String {
        self.node_with(op, inputs, output, Vec::new())
    }

    fn node_with(
        &mut self,
        op: &str,
        inputs: &[&str],
        output: &str,
        attribute: Vec<AttributeProto>,
    ) -> String {
        self.nodes.push(NodeProto {
            input: inputs.iter().map(|s| s.to_string()).collect(),
            output: vec![output.into()],
            name: format!("{op}_{}", self.nodes.len()),
            op_type: op.into(),
            attribute,
        });
        output.into()
    }
}

fn int_attribute(name: &str, value: i64) -> AttributeProto {
    AttributeProto { name: name.into(), i: value, r#type: ATTRIBUTE_INT }
}

/// A `[batch, width]` tensor of `elem_type`.
fn batch_of(name: &str, elem_type: i32, width: Option<usize>) -> ValueInfoProto {
    let mut dim = vec![Dimension { dim_value: 0, dim_param: "batch".into() }];
    if let Some(w) = width {
        dim.push(Dimension { dim_value: w as i64, dim_param: String::new() });
    }
    ValueInfoProto {
        name: name.into(),
        r#type: Some(TypeProto {
            tensor_type: Some(TensorType { elem_type, shape: Some(TensorShapeProto { dim }) }),
        }),
    }
}

/// The ONNX model's bytes.
pub fn model(policy: &NeuralPolicy) -> Vec<u8> {
    let mut g = Builder::default();
    let net = policy.net.to_data();
    let mut x = "observation".to_string();
    let last = net.layers.len() - 1;
    for (l, layer) in net.layers.iter().enumerate() {
        let w = g.constant(&format!("w{l}"), &[layer.inputs, layer.outputs], &layer.weight);
        let b = g.constant(&format!("b{l}"), &[layer.outputs], &layer.bias);
        x = g.node("Gemm", &[&x, &w, &b], &format!("dense{l}"));
        if l < last {
            let op = match net.activation {
                Activation::Relu => "Relu",
                Activation::Tanh => "Tanh",
            };
            x = g.node(op, &[&x], &format!("hidden{l}"));
        }
    }
    let outputs = match &policy.head {
        Head::Squashed { clip_mean, low, high } => {
            if *clip_mean > 0.0 {
                let lo = g.constant("clip_low", &[], &[-clip_mean]);
                let hi = g.constant("clip_high", &[], &[*clip_mean]);
                x = g.node("Clip", &[&x, &lo, &hi], "mean_clipped");
            }
            let n = low.len();
            let range: Vec<f32> = low.iter().zip(high).map(|(l, h)| h - l).collect();
            let one = g.constant("one", &[], &[1.0]);
            let half = g.constant("half", &[], &[0.5]);
            let range = g.constant("action_range", &[n], &range);
            let low = g.constant("action_low", &[n], low);
            x = g.node("Tanh", &[&x], "unit_action");
            x = g.node("Add", &[&x, &one], "unit_plus_one");
            x = g.node("Mul", &[&half, &x], "fraction");
            x = g.node("Mul", &[&x, &range], "offset");
            g.node("Add", &[&low, &x], "action");
            vec![batch_of("action", FLOAT, Some(n))]
        }
        Head::Argmax => {
            let q = g.node("Identity", &[&x], "q_values");
            let argmax = vec![int_attribute("axis", 1), int_attribute("keepdims", 0)];
            g.node_with("ArgMax", &[&q], "action", argmax);
            vec![
                batch_of("q_values", FLOAT, Some(policy.net.outputs())),
                batch_of("action", INT64, None),
            ]
        }
    };
    let graph = GraphProto {
        node: g.nodes,
        name: format!("snakelab_{}", policy.identifier()),
        initializer: g.initializers,
        doc_string: format!("{} policy learned by snakelab", policy.task),
        input: vec![batch_of("observation", FLOAT, Some(policy.inputs()))],
        output: outputs,
    };
    ModelProto {
        ir_version: IR_VERSION,
        producer_name: "snakelab".into(),
        producer_version: env!("CARGO_PKG_VERSION").into(),
        doc_string: String::new(),
        graph: Some(graph),
        opset_import: vec![OperatorSetIdProto { domain: String::new(), version: OPSET }],
    }
    .encode_to_vec()
}
