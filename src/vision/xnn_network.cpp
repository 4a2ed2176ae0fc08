// TFLite graph -> XNNPACK subgraph (Debian 12's libxnnpack, git snapshot 2022-02-16).
// THE one file that calls XNNPACK: its API changed upstream after this snapshot.
// Mapping (docs/tflite.md "XNNPACK"): CONCATENATION as a last operator becomes extra outputs
// joined on the host; a channel STRIDED_SLICE becomes an exact 1×1 convolution with a 0/1 matrix;
// MEAN over H,W becomes global average pooling (+ reshape); fused activations become clamps.
#include "dqm/vision/network.hpp"

#include <pthreadpool.h>
#include <xnnpack.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <set>

namespace dqm::vision {

namespace {

void initXnnpack() {
  static std::once_flag once;
  static xnn_status status = xnn_status_success;
  std::call_once(once, [] { status = xnn_initialize(nullptr); });
  if (status != xnn_status_success) throw ModelError("XNNPACK", "xnn_initialize failed (unsupported CPU?)");
}

std::pair<float, float> clampRange(Activation a) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  switch (a) {
    case Activation::kRelu: return {0.0f, inf};
    case Activation::kRelu6: return {0.0f, 6.0f};
    case Activation::kReluN1To1: return {-1.0f, 1.0f};
    default: return {-inf, inf};
  }
}

/// A host-side concatenation: output = join of `parts` along `axis`.
struct HostConcat {
  int model_output = 0;  // index into model.outputs
  int axis = 0;
  std::vector<int> parts;  // tensor indices
};

}  // namespace

struct Network::Impl {
  Model model;
  xnn_subgraph_t subgraph = nullptr;
  xnn_runtime_t runtime = nullptr;
  pthreadpool_t pool = nullptr;
  std::map<int, std::uint32_t> values;       // tensor -> xnn value id (activations / first definition)
  std::map<int, std::vector<float>> buffers;  // external tensors' host storage
  std::map<int, std::uint32_t> external_ids;   // tensor -> external id
  std::deque<std::vector<float>> extra_constants;  // derived constants (must outlive the runtime)
  std::vector<HostConcat> concats;
  std::vector<int> wanted;                    // model output indices requested
  std::vector<std::vector<float>> joined;     // per model output, for host concatenations
  std::vector<xnn_external_value> externals;

  ~Impl() {
    if (runtime) xnn_delete_runtime(runtime);
    if (subgraph) xnn_delete_subgraph(subgraph);
    if (pool) pthreadpool_destroy(pool);
  }

  [[noreturn]] void fail(const std::string& m) const { throw ModelError(model.file, m); }
  void check(xnn_status s, const OpInfo& op, const char* what) const {
    if (s != xnn_status_success)
      fail(std::string("XNNPACK rejected ") + opName(op.code) + " (" + what + "), status " + std::to_string(s));
  }

  static std::vector<std::size_t> dims(const std::vector<int>& shape) {
    return {shape.begin(), shape.end()};
  }

  /// Value for a tensor; constants are defined over their folded data.
  std::uint32_t value(int t) {
    if (auto it = values.find(t); it != values.end()) return it->second;
    const TensorInfo& info = model.tensor(t);
    const auto d = dims(info.shape);
    std::uint32_t id = XNN_INVALID_VALUE_ID;
    std::uint32_t ext = XNN_INVALID_VALUE_ID, flags = 0;
    const void* data = nullptr;
    if (info.constant) {
      if (info.type == TensorType::kInt32) fail("INT32 tensor '" + info.name + "' used as data");
      data = constData(info);
    } else if (auto e = external_ids.find(t); e != external_ids.end()) {
      ext = e->second;
      const bool isInput = std::find(model.inputs.begin(), model.inputs.end(), t) != model.inputs.end();
      flags = isInput ? XNN_VALUE_FLAG_EXTERNAL_INPUT : XNN_VALUE_FLAG_EXTERNAL_OUTPUT;
    }
    if (xnn_define_tensor_value(subgraph, xnn_datatype_fp32, d.size(), d.data(), data, ext, flags, &id) !=
        xnn_status_success)
      fail("XNNPACK rejected tensor '" + info.name + "'");
    values[t] = id;
    return id;
  }

  /// A float constant's data, after checking it holds exactly as many values as its shape says
  /// (a corrupt shape would otherwise make XNNPACK read past the buffer).
  const float* constData(const TensorInfo& t) const {
    if (t.values.size() != t.elements())
      fail("constant '" + t.name + "' holds " + std::to_string(t.values.size()) + " values, its shape says " +
           std::to_string(t.elements()));
    return t.values.data();
  }

  /// Output spatial size of a window op (TensorFlow's SAME / VALID rules).
  static long long windowOut(long long in, long long k, long long stride, long long dilation, bool same) {
    if (stride <= 0) return -1;
    const long long eff = (k - 1) * dilation + 1;  // 64-bit: a file's strides/dilations may be huge
    return same ? (in + stride - 1) / stride : (in - eff + stride) / stride;
  }
  /// Checks that a 4-D window op's output tensor has the shape the op produces.
  void checkWindow(const OpInfo& op, const std::vector<int>& x, const std::vector<int>& y, int kh, int kw, int cout,
                   int dh, int dw) const {
    const bool same = op.padding == Padding::kSame;
    if (x.size() != 4 || y.size() != 4 || x[0] != y[0] || y[3] != cout ||
        y[1] != windowOut(x[1], kh, op.stride_h, dh, same) || y[2] != windowOut(x[2], kw, op.stride_w, dw, same))
      fail(std::string(opName(op.code)) + ": output shape does not match its input, filter and strides");
  }

  /// Checks that a unary op's output has as many elements as its input.
  void sameSize(const OpInfo& op, const TensorInfo& outInfo) const {
    if (model.tensor(required(op, 0)).elements() != outInfo.elements())
      fail(std::string(opName(op.code)) + ": output size differs from the input's");
  }
  /// Checks that a binary op's output has the numpy-broadcast shape of its inputs.
  void broadcastShape(const OpInfo& op, const TensorInfo& outInfo) const {
    auto a = model.tensor(required(op, 0)).shape, b = model.tensor(required(op, 1)).shape;
    const std::size_t r = std::max(a.size(), b.size());
    a.insert(a.begin(), r - a.size(), 1);
    b.insert(b.begin(), r - b.size(), 1);
    std::vector<int> y(r);
    for (std::size_t i = 0; i < r; ++i) {
      if (a[i] != b[i] && a[i] != 1 && b[i] != 1) fail(std::string(opName(op.code)) + ": inputs do not broadcast");
      y[i] = std::max(a[i], b[i]);
    }
    auto o = outInfo.shape;
    o.insert(o.begin(), r > o.size() ? r - o.size() : 0, 1);
    if (o != y) fail(std::string(opName(op.code)) + ": output shape is not the inputs' broadcast shape");
  }

  /// A constant or internal value with explicit dims (data may be null for an internal value).
  std::uint32_t defineValue(const std::vector<std::size_t>& d, const float* data) {
    std::uint32_t id = XNN_INVALID_VALUE_ID;
    if (xnn_define_tensor_value(subgraph, xnn_datatype_fp32, d.size(), d.data(), data, XNN_INVALID_VALUE_ID, 0,
                                &id) != xnn_status_success)
      fail("XNNPACK rejected an internal tensor");
    return id;
  }

  std::uint32_t zeros(std::size_t n) {
    extra_constants.emplace_back(n, 0.0f);
    return defineValue({n}, extra_constants.back().data());
  }

  /// Bias value or zeros when the optional input is absent.
  std::uint32_t bias(const OpInfo& op, std::size_t index, std::size_t n) {
    if (op.inputs.size() > index && op.inputs[index] != -1) {  // -1: TFLite's omitted optional input
      const TensorInfo& b = model.tensor(op.inputs[index]);
      if (!b.constant || b.elements() != n) fail(std::string(opName(op.code)) + ": bias is not a constant of " + std::to_string(n));
      return defineValue({n}, constData(b));
    }
    return zeros(n);
  }

  const TensorInfo& constInput(const OpInfo& op, std::size_t i, const char* what) const {
    if (op.inputs.size() <= i || op.inputs[i] < 0 || !model.tensor(op.inputs[i]).constant)
      fail(std::string(opName(op.code)) + ": " + what + " must be a constant");
    return model.tensor(op.inputs[i]);
  }

  /// Input `i` of `op`, which this operator requires: a ModelError when the operator has fewer
  /// inputs or names it absent (-1, TFLite's "optional input omitted"). Optional inputs (a bias, a
  /// PAD constant) are read through bias() / their own checks instead.
  int required(const OpInfo& op, std::size_t i) const {
    if (i >= op.inputs.size())
      fail(std::string(opName(op.code)) + " has " + std::to_string(op.inputs.size()) + " inputs, needs at least " +
           std::to_string(i + 1));
    if (op.inputs[i] < 0) fail(std::string(opName(op.code)) + ": required input " + std::to_string(i) + " is absent");
    return op.inputs[i];
  }

  /// Input i of op as an XNNPACK value, and its shape.
  std::uint32_t input(const OpInfo& op, std::size_t i) { return value(required(op, i)); }
  const std::vector<int>& inputShape(const OpInfo& op, std::size_t i) const { return model.tensor(required(op, i)).shape; }

  /// Where an operator writes: its output tensor, the clamp of its fused activation, and the
  /// padding flag.
  struct Destination {
    int out;
    const TensorInfo& info;
    float lo, hi;
    std::uint32_t same;
  };

  void defineConv2D(const OpInfo& op, const Destination& dst) {
    const TensorInfo& w = constInput(op, 1, "filter");  // OHWI
    if (w.shape.size() != 4 || inputShape(op, 0).size() != 4) fail("CONV_2D needs 4-D input and filter");
    const auto cin = static_cast<std::size_t>(inputShape(op, 0)[3]);
    const auto gin = static_cast<std::size_t>(w.shape[3]);
    const auto cout = static_cast<std::size_t>(w.shape[0]);
    if (cin % gin != 0) fail("CONV_2D: input channels not a multiple of filter channels");
    const auto groups = static_cast<std::uint32_t>(cin / gin);
    if (cout % groups != 0) fail("CONV_2D: output channels not a multiple of the groups");
    checkWindow(op, inputShape(op, 0), dst.info.shape, w.shape[1], w.shape[2], w.shape[0], op.dilation_h, op.dilation_w);
    const std::uint32_t x = input(op, 0);
    const std::uint32_t f = defineValue(dims(w.shape), constData(w));
    check(xnn_define_convolution_2d(subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(w.shape[1]),
                                    static_cast<std::uint32_t>(w.shape[2]), static_cast<std::uint32_t>(op.stride_h),
                                    static_cast<std::uint32_t>(op.stride_w), static_cast<std::uint32_t>(op.dilation_h),
                                    static_cast<std::uint32_t>(op.dilation_w), groups, gin, cout / groups, dst.lo, dst.hi, x, f,
                                    bias(op, 2, cout), value(dst.out), dst.same),
          op, "convolution_2d");
  }

  void defineDepthwiseConv2D(const OpInfo& op, const Destination& dst) {
    const TensorInfo& w = constInput(op, 1, "filter");  // [1, H, W, C·m]
    if (w.shape.size() != 4 || inputShape(op, 0).size() != 4 || w.shape[0] != 1 || op.depth_multiplier <= 0 ||
        w.shape[3] != static_cast<long long>(inputShape(op, 0)[3]) * op.depth_multiplier)
      fail("DEPTHWISE_CONV_2D: filter must be [1, H, W, C*multiplier] for a 4-D input");
    checkWindow(op, inputShape(op, 0), dst.info.shape, w.shape[1], w.shape[2], w.shape[3], op.dilation_h, op.dilation_w);
    const auto c = static_cast<std::size_t>(inputShape(op, 0).at(3));
    const std::uint32_t x = input(op, 0);
    const std::uint32_t f = defineValue(dims(w.shape), constData(w));
    check(xnn_define_depthwise_convolution_2d(
              subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(w.shape[1]), static_cast<std::uint32_t>(w.shape[2]),
              static_cast<std::uint32_t>(op.stride_h), static_cast<std::uint32_t>(op.stride_w),
              static_cast<std::uint32_t>(op.dilation_h), static_cast<std::uint32_t>(op.dilation_w),
              static_cast<std::uint32_t>(op.depth_multiplier), c, dst.lo, dst.hi, x, f,
              bias(op, 2, static_cast<std::size_t>(w.shape[3])), value(dst.out), dst.same),
          op, "depthwise_convolution_2d");
  }

  void defineMaxPool2D(const OpInfo& op, const Destination& dst) {
    if (inputShape(op, 0).size() != 4) fail("MAX_POOL_2D needs a 4-D input");
    checkWindow(op, inputShape(op, 0), dst.info.shape, op.filter_h, op.filter_w, inputShape(op, 0)[3], 1, 1);
    check(xnn_define_max_pooling_2d(subgraph, 0, 0, 0, 0, static_cast<std::uint32_t>(op.filter_h),
                                    static_cast<std::uint32_t>(op.filter_w), static_cast<std::uint32_t>(op.stride_h),
                                    static_cast<std::uint32_t>(op.stride_w), 1, 1, dst.lo, dst.hi, input(op, 0), value(dst.out), dst.same),
          op, "max_pooling_2d");
  }

  void definePRelu(const OpInfo& op, const Destination& dst) {
    const TensorInfo& s = constInput(op, 1, "slope");
    if (inputShape(op, 0).empty()) fail("PRELU of a scalar");
    const auto c = static_cast<std::size_t>(inputShape(op, 0).back());
    if (s.elements() != c) fail("PRELU: slope must have one value per channel");
    sameSize(op, dst.info);
    const std::uint32_t x = input(op, 0);
    check(xnn_define_prelu(subgraph, x, defineValue({c}, s.values.data()), value(dst.out), 0), op, "prelu");
  }

  void definePad(const OpInfo& op, const Destination& dst) {
    const TensorInfo& p = constInput(op, 1, "paddings");
    const std::size_t rank = inputShape(op, 0).size();
    if (p.ints.size() != 2 * rank) fail("PAD: paddings must be [rank, 2] INT32");
    if (op.inputs.size() > 2 && op.inputs[2] != -1) fail("PAD with a constant value is not supported");
    std::vector<std::size_t> pre(rank), post(rank);
    for (std::size_t i = 0; i < rank; ++i) {
      if (p.ints[2 * i] < 0 || p.ints[2 * i + 1] < 0) fail("PAD: negative padding");
      pre[i] = static_cast<std::size_t>(p.ints[2 * i]);
      post[i] = static_cast<std::size_t>(p.ints[2 * i + 1]);
    }
    check(xnn_define_static_constant_pad(subgraph, pre.data(), post.data(), 0.0f, input(op, 0), value(dst.out), 0), op,
          "static_constant_pad");
  }

  void defineResizeBilinear(const OpInfo& op, const Destination& dst) {
    // Flags: 0 = half-pixel centres (TF half_pixel_centers), ALIGN_CORNERS, or TF legacy.
    const std::uint32_t flags = op.align_corners ? XNN_FLAG_ALIGN_CORNERS
                                : op.half_pixel_centers ? 0u
                                                        : XNN_FLAG_TENSORFLOW_LEGACY_MODE;
    if (dst.info.shape.size() != 4 || inputShape(op, 0).size() != 4) fail("RESIZE_BILINEAR needs 4-D input and output");
    check(xnn_define_static_resize_bilinear_2d(subgraph, static_cast<std::size_t>(dst.info.shape[1]),
                                               static_cast<std::size_t>(dst.info.shape[2]), input(op, 0), value(dst.out), flags),
          op, "static_resize_bilinear_2d");
  }

  void defineFullyConnected(const OpInfo& op, const Destination& dst) {
    const TensorInfo& w = constInput(op, 1, "weights");  // [out, in]
    if (w.shape.size() != 2) fail("FULLY_CONNECTED: weights must be 2-D");
    {
      const std::size_t inElems = model.tensor(required(op, 0)).elements();
      const auto k = static_cast<std::size_t>(w.shape[1]), n = static_cast<std::size_t>(w.shape[0]);
      if (k == 0 || inElems % k != 0 || dst.info.elements() != inElems / k * n)
        fail("FULLY_CONNECTED: input, weights and output sizes do not agree");
    }
    const std::uint32_t x = input(op, 0);
    const std::uint32_t f = defineValue(dims(w.shape), constData(w));
    check(xnn_define_fully_connected(subgraph, dst.lo, dst.hi, x, f, bias(op, 2, static_cast<std::size_t>(w.shape[0])),
                                     value(dst.out), 0),
          op, "fully_connected");
  }

  void defineMean(const OpInfo& op, const Destination& dst) {
    const TensorInfo& axes = constInput(op, 1, "axes");
    std::vector<int> a = axes.ints;
    std::sort(a.begin(), a.end());
    if (inputShape(op, 0).size() != 4 || a != std::vector<int>{1, 2}) fail("MEAN is supported over axes {1,2} of NHWC only");
    const auto c = static_cast<std::size_t>(inputShape(op, 0)[3]);
    const auto n = static_cast<std::size_t>(inputShape(op, 0)[0]);
    const std::uint32_t x = input(op, 0);
    if (dst.info.shape.size() == 4) {
      check(xnn_define_global_average_pooling_2d(subgraph, dst.lo, dst.hi, x, value(dst.out), 0), op, "global_average_pooling_2d");
    } else {
      const std::uint32_t mid = defineValue({n, 1, 1, c}, nullptr);
      check(xnn_define_global_average_pooling_2d(subgraph, dst.lo, dst.hi, x, mid, 0), op, "global_average_pooling_2d");
      const auto d = dims(dst.info.shape);
      check(xnn_define_static_reshape(subgraph, d.size(), d.data(), mid, value(dst.out), 0), op, "static_reshape");
    }
  }

  void defineStridedSlice(const OpInfo& op, const Destination& dst) {
    // Only a slice of the last (channel) axis: [begin, end) of C, everything else whole, stride 1.
    const std::vector<int>& s = inputShape(op, 0);
    const std::size_t rank = s.size();
    const auto& b = constInput(op, 1, "begin").ints;
    const auto& e = constInput(op, 2, "end").ints;
    const auto& st = constInput(op, 3, "strides").ints;
    if (rank != 4 || b.size() != rank || e.size() != rank || st.size() != rank || op.ellipsis_mask ||
        op.new_axis_mask || op.shrink_axis_mask)
      fail("STRIDED_SLICE: only 4-D channel slices are supported");
    for (std::size_t i = 0; i < rank; ++i) {
      const bool whole = ((op.begin_mask >> i) & 1 || b[i] == 0) && ((op.end_mask >> i) & 1 || e[i] == s[i]);
      if (st[i] != 1 || (i + 1 < rank && !whole)) fail("STRIDED_SLICE: only stride-1 channel slices are supported");
    }
    const int cin = s[3];
    const int begin = (op.begin_mask & 8) ? 0 : (b[3] < 0 ? b[3] + cin : b[3]);
    const int end = (op.end_mask & 8) ? cin : (e[3] < 0 ? e[3] + cin : std::min(e[3], cin));
    if (begin < 0 || end <= begin) fail("STRIDED_SLICE: empty channel range");
    const auto cout = static_cast<std::size_t>(end - begin);
    // Exact: each output is 1·x + 0·(others) (docs/tflite.md "XNNPACK").
    extra_constants.emplace_back(cout * static_cast<std::size_t>(cin), 0.0f);
    auto& w = extra_constants.back();
    for (std::size_t o = 0; o < cout; ++o) w[o * static_cast<std::size_t>(cin) + o + static_cast<std::size_t>(begin)] = 1.0f;
    const std::uint32_t x = input(op, 0);
    const std::uint32_t f = defineValue({cout, 1, 1, static_cast<std::size_t>(cin)}, w.data());
    constexpr float inf = std::numeric_limits<float>::infinity();
    check(xnn_define_convolution_2d(subgraph, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, static_cast<std::size_t>(cin), cout,
                                    -inf, inf, x, f, zeros(cout), value(dst.out), 0),
          op, "convolution_2d (channel slice)");
  }

  /// One operator into the subgraph: the kinds with filters, windows or checks of their own by
  /// their own function (defineConv2D, ...), the element-wise ones here.
  void define(const OpInfo& op) {
    const auto [lo, hi] = clampRange(op.activation);
    if (op.outputs.empty() || op.outputs[0] < 0) fail(std::string(opName(op.code)) + " has no output");
    const int out = op.outputs[0];
    const Destination dst{out, model.tensor(out), lo, hi,
                          op.padding == Padding::kSame ? XNN_FLAG_TENSORFLOW_SAME_PADDING : 0u};
    switch (op.code) {
      case OpCode::kConv2D: return defineConv2D(op, dst);
      case OpCode::kDepthwiseConv2D: return defineDepthwiseConv2D(op, dst);
      case OpCode::kMaxPool2D: return defineMaxPool2D(op, dst);
      case OpCode::kAdd:
        broadcastShape(op, dst.info);
        check(xnn_define_add2(subgraph, dst.lo, dst.hi, input(op, 0), input(op, 1), value(dst.out), 0), op, "add2");
        return;
      case OpCode::kMul:
        broadcastShape(op, dst.info);
        check(xnn_define_multiply2(subgraph, dst.lo, dst.hi, input(op, 0), input(op, 1), value(dst.out), 0), op, "multiply2");
        return;
      case OpCode::kLogistic:
        sameSize(op, dst.info);
        check(xnn_define_sigmoid(subgraph, input(op, 0), value(dst.out), 0), op, "sigmoid");
        return;
      case OpCode::kPRelu: return definePRelu(op, dst);
      case OpCode::kPad: return definePad(op, dst);
      case OpCode::kReshape: {
        sameSize(op, dst.info);
        const auto d = dims(dst.info.shape);
        check(xnn_define_static_reshape(subgraph, d.size(), d.data(), input(op, 0), value(dst.out), 0), op, "static_reshape");
        return;
      }
      case OpCode::kResizeBilinear: return defineResizeBilinear(op, dst);
      case OpCode::kDepthToSpace:
        check(xnn_define_depth_to_space(subgraph, input(op, 0), value(dst.out), static_cast<std::uint32_t>(op.block_size), 0), op,
              "depth_to_space");
        return;
      case OpCode::kFullyConnected: return defineFullyConnected(op, dst);
      case OpCode::kMean: return defineMean(op, dst);
      case OpCode::kStridedSlice: return defineStridedSlice(op, dst);
      case OpCode::kConcatenation:
        fail("CONCATENATION is supported only as a last operator producing a model output");
      case OpCode::kDequantize:
      case OpCode::kDensify:
        fail(std::string(opName(op.code)) + " of a non-constant");
    }
  }

  void build(const std::vector<int>& requested, int threads) {
    initXnnpack();
    const auto& ops = model.ops;
    std::map<int, std::size_t> producer;
    std::map<int, int> consumers;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      for (int t : ops[i].outputs) producer[t] = i;
      for (int t : ops[i].inputs)
        if (t >= 0) ++consumers[t];
    }
    wanted = requested;
    if (wanted.empty())
      for (std::size_t i = 0; i < model.outputs.size(); ++i) wanted.push_back(static_cast<int>(i));
    joined.assign(model.outputs.size(), {});

    // Tensors that leave XNNPACK: the wanted outputs, or the parts of a last-op concatenation.
    std::vector<int> externalOutputs;
    std::set<std::size_t> hostOps;
    for (int w : wanted) {
      if (w < 0 || static_cast<std::size_t>(w) >= model.outputs.size()) fail("requested output index out of range");
      const int t = model.outputs[static_cast<std::size_t>(w)];
      auto p = producer.find(t);
      if (p != producer.end() && ops[p->second].code == OpCode::kConcatenation) {
        const OpInfo& c = ops[p->second];
        if (consumers[t] != 0) fail("CONCATENATION whose result feeds other operators is not supported");
        const int rank = static_cast<int>(model.tensor(t).shape.size());
        concats.push_back({w, c.axis < 0 ? c.axis + rank : c.axis, c.inputs});
        hostOps.insert(p->second);
        if (c.inputs.empty()) fail("CONCATENATION without inputs");
        for (int part : c.inputs) {
          if (model.tensor(part).constant) fail("CONCATENATION of a constant is not supported");
          externalOutputs.push_back(part);
        }
      } else {
        externalOutputs.push_back(t);
      }
    }
    std::sort(externalOutputs.begin(), externalOutputs.end());
    externalOutputs.erase(std::unique(externalOutputs.begin(), externalOutputs.end()), externalOutputs.end());

    // Keep only operators some external output depends on.
    std::set<int> needed(externalOutputs.begin(), externalOutputs.end());
    std::vector<bool> keep(ops.size(), false);
    for (std::size_t i = ops.size(); i-- > 0;) {
      if (hostOps.count(i)) continue;
      bool useful = false;
      for (int t : ops[i].outputs) useful = useful || needed.count(t);
      if (!useful) continue;
      keep[i] = true;
      for (int t : ops[i].inputs)
        if (t >= 0) needed.insert(t);
    }

    std::uint32_t nextExternal = 0;
    for (int t : model.inputs) external_ids[t] = nextExternal++;
    for (int t : externalOutputs) {
      if (external_ids.count(t)) fail("a model input is also an output");
      external_ids[t] = nextExternal++;
    }
    if (xnn_create_subgraph(nextExternal, 0, &subgraph) != xnn_status_success) fail("xnn_create_subgraph failed");
    for (int t : model.inputs) value(t);
    // Dataflow, again here (the reader checks it too, but a Model may be made by hand): an
    // operator reads only graph inputs, constants and what an earlier operator wrote.
    std::set<int> written(model.inputs.begin(), model.inputs.end());
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (!keep[i]) continue;
      for (int t : ops[i].inputs)
        if (t != -1 && !model.tensor(t).constant && !written.count(t))
          fail(std::string(opName(ops[i].code)) + " (operator " + std::to_string(i) + ") reads tensor '" +
               model.tensor(t).name + "' before any operator writes it");
      define(ops[i]);
      written.insert(ops[i].outputs.begin(), ops[i].outputs.end());
    }
    for (int t : externalOutputs)
      if (!values.count(t)) fail("output tensor '" + model.tensor(t).name + "' is produced by no operator");

    if (threads > 1) pool = pthreadpool_create(static_cast<std::size_t>(threads));
    if (xnn_create_runtime_v2(subgraph, pool, 0, &runtime) != xnn_status_success) fail("xnn_create_runtime_v2 failed");
    for (auto& [t, id] : external_ids) {
      buffers[t].assign(model.tensor(t).elements(), 0.0f);
      externals.push_back({id, buffers[t].data()});
    }
    if (xnn_setup_runtime(runtime, externals.size(), externals.data()) != xnn_status_success)
      fail("xnn_setup_runtime failed");
    for (const auto& c : concats) joined[static_cast<std::size_t>(c.model_output)].assign(
        model.tensor(model.outputs[static_cast<std::size_t>(c.model_output)]).elements(), 0.0f);
  }

  void joinOnHost() {
    for (const auto& c : concats) {
      auto& dst = joined[static_cast<std::size_t>(c.model_output)];
      const auto& shape = model.tensor(model.outputs[static_cast<std::size_t>(c.model_output)]).shape;
      std::size_t outer = 1;
      for (int i = 0; i < c.axis; ++i) outer *= static_cast<std::size_t>(shape[static_cast<std::size_t>(i)]);
      std::size_t pos = 0;
      for (std::size_t o = 0; o < outer; ++o)
        for (int part : c.parts) {
          const auto& src = buffers.at(part);
          const std::size_t chunk = src.size() / outer;
          std::memcpy(dst.data() + pos, src.data() + o * chunk, chunk * sizeof(float));
          pos += chunk;
        }
    }
  }
};

/// Every failure of the builder is a ModelError (a library exception from a container or an
/// allocation is turned into one), so a bad model never ends in std::terminate.
Network::Network(const Model& model, std::vector<int> outputs, int threads) : impl_(std::make_unique<Impl>()) {
  impl_->model = model;
  try {
    impl_->build(outputs, threads);
  } catch (const ModelError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw ModelError(model.file, "the network needs more memory than is available");
  } catch (const std::exception& e) {
    throw ModelError(model.file, std::string("malformed model (") + e.what() + ")");
  }
}
Network::~Network() = default;
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;

std::span<float> Network::input(std::size_t i) { return impl_->buffers.at(impl_->model.inputs.at(i)); }
const std::vector<int>& Network::inputShape(std::size_t i) const {
  return impl_->model.tensor(impl_->model.inputs.at(i)).shape;
}
std::span<const float> Network::output(std::size_t i) const {
  if (!impl_->joined.at(i).empty()) return impl_->joined[i];
  const int t = impl_->model.outputs.at(i);
  auto it = impl_->buffers.find(t);
  if (it == impl_->buffers.end()) throw ModelError(impl_->model.file, "output " + std::to_string(i) + " was not requested");
  return it->second;
}
const std::vector<int>& Network::outputShape(std::size_t i) const {
  return impl_->model.tensor(impl_->model.outputs.at(i)).shape;
}
std::size_t Network::outputCount() const { return impl_->model.outputs.size(); }

void Network::run() {
  if (xnn_invoke_runtime(impl_->runtime) != xnn_status_success) throw ModelError(impl_->model.file, "xnn_invoke_runtime failed");
  impl_->joinOnHost();
}

}  // namespace dqm::vision
