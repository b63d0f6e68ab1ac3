//! A network policy as one C99 header: the weights as `static const` arrays and a forward pass
//! that allocates nothing and needs nothing beyond `<math.h>`'s `tanhf` (or, with
//! [`CMath::OwnTanh`], not even that), ending in the deterministic action scaled to the robot's
//! bounds, or DQN's greedy action. On AVR the arrays go to flash with `PROGMEM`.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::export::c_header::{ROM_MACROS, c_float};
use crate::export::footprint::Footprint;
use crate::export::int8::{Int8Error, Int8Net};
use crate::export::neural::{Head, NeuralPolicy};
use crate::nn::activation::Activation;
use crate::nn::mlp::Mlp;

/// Where `tanh` comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CMath {
    /// `<math.h>`'s `tanhf`.
    #[default]
    Libm,
    /// A polynomial `exp` and `tanh` in the header, for targets without a maths library.
    OwnTanh,
}

/// How the weights are stored.
#[derive(Clone, Debug, PartialEq)]
pub enum CWeights {
    /// 32-bit floats, the learned values exactly.
    Float,
    /// 8-bit weights with per-layer scales, and the error measured on recorded observations.
    Int8(Int8Error),
}

/// Everything the writer needs to know beyond the policy.
#[derive(Clone, Debug, PartialEq)]
pub struct COptions {
    /// C identifier prefix of everything the header defines (`pendulum` → `pendulum_act`).
    pub prefix: String,
    /// Where `tanh` comes from.
    pub math: CMath,
    /// How the weights are stored.
    pub weights: CWeights,
}

/// What a caller (the page, the CLI) chooses about a C export; the default is float weights
/// with `<math.h>`.
#[cfg_attr(feature = "ts", derive(specta::Type))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CChoice {
    /// Our own `tanh` instead of `<math.h>`'s.
    pub own_tanh: bool,
    /// 8-bit weights with per-layer scales.
    pub int8: bool,
}

/// The header for `choice`, its names prefixed with [`NeuralPolicy::identifier`]; an int8
/// export measures its error on `observations` (what the policy saw in training, see
/// [`crate::export::int8::MEASURED_OBSERVATIONS`]) and is refused without any.
pub fn export(policy: &NeuralPolicy, choice: CChoice, observations: &[Vec<f32>]) -> Result<String> {
    let weights = if choice.int8 {
        if observations.is_empty() {
            return Err(Error::config(
                "int8",
                "an int8 export measures its error on recorded observations: train first",
            ));
        }
        CWeights::Int8(Int8Net::quantise(&policy.net).error(policy, observations)?)
    } else {
        CWeights::Float
    };
    let math = if choice.own_tanh { CMath::OwnTanh } else { CMath::Libm };
    Ok(header(policy, &COptions { prefix: policy.identifier(), math, weights }))
}

/// The policy's flash and RAM need as [`header`] writes it.
pub fn footprint(policy: &NeuralPolicy, weights: &CWeights) -> Footprint {
    let data = match weights {
        CWeights::Float => 4 * policy.parameters(),
        CWeights::Int8(_) => Int8Net::quantise(&policy.net).bytes(),
    };
    let bounds = match &policy.head {
        Head::Squashed { low, .. } => 8 * low.len(),
        Head::Argmax => 0,
    };
    let widest = policy.net.sizes()[1..].iter().copied().max().unwrap_or(0);
    Footprint { flash: data + bounds, ram: 2 * 4 * widest }
}

/// Renders the header.
pub fn header(policy: &NeuralPolicy, options: &COptions) -> String {
    let p = &options.prefix;
    let up = p.to_uppercase();
    let net = &policy.net;
    let sizes = net.sizes();
    let widest = sizes[1..].iter().copied().max().unwrap_or(0);
    let fp = footprint(policy, &options.weights);
    let mut out = String::new();
    out.push_str(&format!(
        "/* {} policy learned by snakelab: layers {:?}, {} hidden layers, {} parameters.\n",
        policy.task,
        sizes,
        match net.activation() {
            Activation::Relu => "ReLU",
            Activation::Tanh => "tanh",
        },
        policy.parameters()
    ));
    match &options.weights {
        CWeights::Float => out.push_str(" * Weights: 32-bit floats, as learned.\n"),
        CWeights::Int8(e) => out.push_str(&format!(
            " * Weights: int8 with one scale per layer, float biases. Measured on {} recorded\n\
             \x20* observations: worst-case {} error {:e}, greedy action changed on {}.\n",
            e.observations,
            if policy.head == Head::Argmax { "Q-value" } else { "action" },
            e.max_abs,
            e.disagreements
        )),
    }
    out.push_str(&format!(
        " * Memory: {} B of constants in flash, {} B of scratch RAM (two buffers of the widest layer).\n\
         \x20* Arduino Mega 2560: {}.\n",
        fp.flash,
        fp.ram,
        fp.mega_verdict()
    ));
    match policy.head {
        Head::Squashed { .. } => out.push_str(&format!(
            " * Use: float action[{up}_ACTIONS]; {p}_act(observation, action);\n"
        )),
        Head::Argmax => out.push_str(&format!(
            " * Use: int a = {p}_act(observation); ({p}_q_values gives the Q-values.)\n"
        )),
    }
    out.push_str(" * Not reentrant: the scratch buffers are static. */\n");
    out.push_str(&format!("#ifndef SNAKELAB_{up}_H\n#define SNAKELAB_{up}_H\n\n"));
    if options.math == CMath::Libm {
        out.push_str("#include <math.h>\n\n");
    }
    out.push_str(ROM_MACROS);
    out.push_str(&format!(
        "#define {up}_OBSERVATIONS {}\n#define {up}_ACTIONS {}\n#define {up}_WIDEST {widest}\n\n",
        net.inputs(),
        net.outputs()
    ));
    match &options.weights {
        CWeights::Float => float_layers(&mut out, p, net),
        CWeights::Int8(_) => int8_layers(&mut out, p, &Int8Net::quantise(net)),
    }
    if let Head::Squashed { low, high, .. } = &policy.head {
        out.push_str(&c_array("float", &format!("{p}_low"), low.iter().map(|v| c_float(*v))));
        out.push_str(&c_array("float", &format!("{p}_high"), high.iter().map(|v| c_float(*v))));
    }
    out.push_str(&format!("static float {p}_scratch[2][{up}_WIDEST];\n\n"));
    match options.math {
        CMath::Libm => out
            .push_str(&format!("static inline float {p}_tanh(float x) {{ return tanhf(x); }}\n\n")),
        CMath::OwnTanh => out.push_str(&OWN_TANH.replace("PFX", p)),
    }
    out.push_str(&forward(p, net, &options.weights));
    out.push_str(&head(p, &up, &policy.head));
    out.push_str("\n#endif\n");
    out
}

/// `exp` by range reduction and a degree-7 polynomial, then `tanh(x) = 1 − 2 / (e^{2|x|} + 1)`
/// with the sign put back; within about 1e-7 of `tanhf`. `PFX` is replaced by the prefix.
const OWN_TANH: &str = "\
/* tanh without libm: e^a = 2^k e^r with |r| <= ln 2 / 2, e^r by its Taylor polynomial. */
static inline float PFX_exp_small(float a) {
  int k = (int)(a * 1.44269504f + 0.5f);
  float r = a - (float)k * 0.693147181f;
  float e = 1.0f + r * (1.0f + r * (0.5f + r * (1.66666667e-1f + r * (4.16666667e-2f
      + r * (8.33333333e-3f + r * (1.38888889e-3f + r * 1.98412698e-4f))))));
  while (k-- > 0) e *= 2.0f;
  return e;
}

static inline float PFX_tanh(float x) {
  float a = x < 0.0f ? -x : x;
  float t = a > 9.0f ? 1.0f : 1.0f - 2.0f / (PFX_exp_small(2.0f * a) + 1.0f);
  return x < 0.0f ? -t : t;
}

";

fn c_array(ty: &str, name: &str, values: impl Iterator<Item = String>) -> String {
    let values: Vec<String> = values.collect();
    let mut out = format!("static const {ty} {name}[{}] SNAKELAB_ROM = {{\n", values.len());
    for line in values.chunks(8) {
        out.push_str(&format!("  {},\n", line.join(", ")));
    }
    out.push_str("};\n\n");
    out
}

/// `weight` (`[inputs × outputs]`, row-major) as the C arrays store it: one row per output, so
/// the forward pass reads each output's weights in a row (the sum's order stays the inputs').
fn by_output<T: Copy>(weight: &[T], inputs: usize, outputs: usize) -> impl Iterator<Item = T> + '_ {
    (0..outputs).flat_map(move |o| (0..inputs).map(move |i| weight[i * outputs + o]))
}

fn float_layers(out: &mut String, p: &str, net: &Mlp) {
    for (l, layer) in net.to_data().layers.iter().enumerate() {
        let (n_in, n_out) = (layer.inputs, layer.outputs);
        out.push_str(&format!("/* layer {l}: {n_in} -> {n_out}, weight[o * {n_in} + i] */\n"));
        let weights = by_output(&layer.weight, n_in, n_out).map(c_float);
        out.push_str(&c_array("float", &format!("{p}_w{l}"), weights));
        out.push_str(&c_array(
            "float",
            &format!("{p}_b{l}"),
            layer.bias.iter().map(|v| c_float(*v)),
        ));
    }
}

fn int8_layers(out: &mut String, p: &str, net: &Int8Net) {
    for (l, layer) in net.layers.iter().enumerate() {
        let (n_in, n_out) = (layer.inputs, layer.outputs);
        out.push_str(&format!(
            "/* layer {l}: {n_in} -> {n_out}, weight = q[o * {n_in} + i] * {p}_s{l} */\n"
        ));
        let weights = by_output(&layer.weight, n_in, n_out).map(|q| q.to_string());
        out.push_str(&c_array("signed char", &format!("{p}_q{l}"), weights));
        out.push_str(&format!("static const float {p}_s{l} = {};\n", c_float(layer.scale)));
        out.push_str(&c_array(
            "float",
            &format!("{p}_b{l}"),
            layer.bias.iter().map(|v| c_float(*v)),
        ));
    }
}

/// `{p}_forward(obs)`: every layer in turn through the two scratch buffers; returns the output.
fn forward(p: &str, net: &Mlp, weights: &CWeights) -> String {
    let mut out = format!(
        "/* The network's outputs for one observation: sum over inputs in order, plus the bias. */\n\
         static inline const float *{p}_forward(const float *obs) {{\n\
         \x20 const float *x = obs;\n\
         \x20 float *y;\n\
         \x20 int i, o;\n"
    );
    let sizes = net.sizes();
    for l in 0..net.layers() {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        let (term, finish) = match weights {
            CWeights::Float => (
                format!("x[i] * SNAKELAB_FLOAT(&{p}_w{l}[o * {n_in} + i])"),
                format!("acc + SNAKELAB_FLOAT(&{p}_b{l}[o])"),
            ),
            CWeights::Int8(_) => (
                format!("x[i] * (float)SNAKELAB_INT8(&{p}_q{l}[o * {n_in} + i])"),
                format!("acc * {p}_s{l} + SNAKELAB_FLOAT(&{p}_b{l}[o])"),
            ),
        };
        let activate = if l + 1 == net.layers() {
            String::new()
        } else {
            match net.activation() {
                Activation::Relu => "    if (!(y[o] > 0.0f)) y[o] = 0.0f;\n".into(),
                Activation::Tanh => format!("    y[o] = {p}_tanh(y[o]);\n"),
            }
        };
        out.push_str(&format!(
            "  y = {p}_scratch[{}];\n\
             \x20 for (o = 0; o < {n_out}; ++o) {{\n\
             \x20   float acc = 0.0f;\n\
             \x20   for (i = 0; i < {n_in}; ++i) acc += {term};\n\
             \x20   y[o] = {finish};\n{activate}\
             \x20 }}\n\
             \x20 x = y;\n",
            l % 2
        ));
    }
    out.push_str("  return x;\n}\n\n");
    out
}

/// `{p}_act`: the squashed, scaled action, or the greedy index.
fn head(p: &str, up: &str, head: &Head) -> String {
    match head {
        Head::Squashed { clip_mean, .. } => {
            let clip = if *clip_mean > 0.0 {
                let c = c_float(*clip_mean);
                format!("    if (m > {c}) m = {c};\n    if (m < -{c}) m = -{c};\n")
            } else {
                String::new()
            };
            format!(
                "/* The deterministic action tanh(mean), scaled from [-1, 1] to [low, high]. */\n\
                 static inline void {p}_act(const float obs[{up}_OBSERVATIONS], float action[{up}_ACTIONS]) {{\n\
                 \x20 const float *mean = {p}_forward(obs);\n\
                 \x20 int a;\n\
                 \x20 for (a = 0; a < {up}_ACTIONS; ++a) {{\n\
                 \x20   float m = mean[a];\n{clip}\
                 \x20   float lo = SNAKELAB_FLOAT(&{p}_low[a]), hi = SNAKELAB_FLOAT(&{p}_high[a]);\n\
                 \x20   action[a] = lo + 0.5f * ({p}_tanh(m) + 1.0f) * (hi - lo);\n\
                 \x20 }}\n\
                 }}\n"
            )
        }
        Head::Argmax => format!(
            "/* The Q-value of every action. */\n\
             static inline void {p}_q_values(const float obs[{up}_OBSERVATIONS], float q[{up}_ACTIONS]) {{\n\
             \x20 const float *out = {p}_forward(obs);\n\
             \x20 int a;\n\
             \x20 for (a = 0; a < {up}_ACTIONS; ++a) q[a] = out[a];\n\
             }}\n\n\
             /* The greedy action: the first with the highest Q-value. */\n\
             static inline int {p}_act(const float obs[{up}_OBSERVATIONS]) {{\n\
             \x20 const float *q = {p}_forward(obs);\n\
             \x20 int a, best = 0;\n\
             \x20 for (a = 1; a < {up}_ACTIONS; ++a) if (q[a] > q[best]) best = a;\n\
             \x20 return best;\n\
             }}\n"
        ),
    }
}
