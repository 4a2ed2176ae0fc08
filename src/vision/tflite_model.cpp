// TFLite reader over the flatbuffers runtime, schema-less: fields are read by slot number
// (vtable offset 4 + 2·slot) as listed in docs/tflite.md "Tables"; every table, vector and
// string is checked by flatbuffers::Verifier before it is read.
#include "dqm/vision/tflite_model.hpp"

#include <flatbuffers/flatbuffers.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>

namespace dqm::vision {

namespace fb = flatbuffers;

const char* opName(OpCode op) {
  switch (op) {
    case OpCode::kAdd: return "ADD";
    case OpCode::kConcatenation: return "CONCATENATION";
    case OpCode::kConv2D: return "CONV_2D";
    case OpCode::kDepthwiseConv2D: return "DEPTHWISE_CONV_2D";
    case OpCode::kDepthToSpace: return "DEPTH_TO_SPACE";
    case OpCode::kDequantize: return "DEQUANTIZE";
    case OpCode::kFullyConnected: return "FULLY_CONNECTED";
    case OpCode::kLogistic: return "LOGISTIC";
    case OpCode::kMaxPool2D: return "MAX_POOL_2D";
    case OpCode::kMul: return "MUL";
    case OpCode::kReshape: return "RESHAPE";
    case OpCode::kResizeBilinear: return "RESIZE_BILINEAR";
    case OpCode::kPad: return "PAD";
    case OpCode::kMean: return "MEAN";
    case OpCode::kStridedSlice: return "STRIDED_SLICE";
    case OpCode::kPRelu: return "PRELU";
    case OpCode::kDensify: return "DENSIFY";
  }
  return "?";
}

std::size_t TensorInfo::elements() const {
  std::size_t n = 1;
  for (int d : shape) n *= static_cast<std::size_t>(d);
  return n;
}

float halfToFloat(std::uint16_t h) {
  // IEEE 754-2008 binary16: 1 sign, 5 exponent (bias 15), 10 fraction bits.
  const std::uint32_t sign = static_cast<std::uint32_t>(h >> 15) << 31;
  const int exp = (h >> 10) & 0x1f;
  const std::uint32_t frac = h & 0x3ffu;
  float magnitude;
  if (exp == 0) {
    magnitude = std::ldexp(static_cast<float>(frac), -24);  // subnormal: frac · 2^-24
  } else if (exp == 31) {
    magnitude = frac ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  } else {
    magnitude = std::ldexp(static_cast<float>(frac | 0x400u), exp - 25);  // 1.frac · 2^(exp-15)
  }
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(magnitude) | sign;
  return std::bit_cast<float>(bits);
}

namespace {

constexpr fb::voffset_t slot(int n) { return static_cast<fb::voffset_t>(4 + 2 * n); }

/// Sparse layout of a constant (SparsityParameters), kept until its DENSIFY is folded.
struct Sparsity {
  std::vector<int> traversal_order;
  struct Dim {
    bool sparse = false;
    int dense_size = 0;
    std::vector<int> segments, indices;
  };
  std::vector<Dim> dims;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> bytes, const std::string& file)
      : bytes_(bytes), file_(file), verifier_(bytes.data(), bytes.size()) {}

  [[noreturn]] void fail(const std::string& what) const { throw ModelError(file_, what); }

  const fb::Table* root() {
    if (bytes_.size() < 8) fail("too short to be a TFLite model (" + std::to_string(bytes_.size()) + " bytes)");
    if (!fb::BufferHasIdentifier(bytes_.data(), "TFL3"))
      fail("not a TFLite model (file identifier is not TFL3)");
    const auto off = fb::ReadScalar<fb::uoffset_t>(bytes_.data());
    if (off < 8 || off >= bytes_.size()) fail("corrupt flatbuffer (root offset out of range)");
    return fb::GetRoot<fb::Table>(bytes_.data());
  }

  void begin(const fb::Table* t, const char* what) {
    if (!t || !t->VerifyTableStart(verifier_)) fail(std::string("corrupt or truncated table ") + what);
  }
  void end() { verifier_.EndTable(); }

  template <typename T>
  T scalar(const fb::Table* t, int s, T def, const char* what) {
    if (!t->VerifyField<T>(verifier_, slot(s), sizeof(T))) fail(std::string("corrupt field ") + what);
    return t->GetField<T>(slot(s), def);
  }

  template <typename T>
  const fb::Vector<T>* vec(const fb::Table* t, int s, const char* what) {
    if (!t->VerifyOffset(verifier_, slot(s))) fail(std::string("corrupt offset of ") + what);
    const auto* p = t->GetPointer<const fb::Vector<T>*>(slot(s));
    if (p && !verifier_.VerifyVector(p)) fail(std::string("corrupt or truncated vector ") + what);
    return p;
  }

  const fb::Table* table(const fb::Table* t, int s, const char* what) {
    if (!t->VerifyOffset(verifier_, slot(s))) fail(std::string("corrupt offset of ") + what);
    return t->GetPointer<const fb::Table*>(slot(s));
  }

  std::string str(const fb::Table* t, int s, const char* what) {
    if (!t->VerifyOffset(verifier_, slot(s))) fail(std::string("corrupt offset of ") + what);
    const auto* p = t->GetPointer<const fb::String*>(slot(s));
    if (!p) return {};
    if (!verifier_.VerifyString(p)) fail(std::string("corrupt string ") + what);
    return p->str();
  }

  std::vector<int> ints(const fb::Table* t, int s, const char* what) {
    std::vector<int> out;
    if (const auto* v = vec<std::int32_t>(t, s, what)) out.assign(v->begin(), v->end());
    return out;
  }

  /// An index vector of a DimensionMetadata (SparseIndexVector union: 1 Int32, 2 Uint16, 3 Uint8).
  std::vector<int> indexVector(const fb::Table* dm, int typeSlot, int valueSlot) {
    const auto type = scalar<std::uint8_t>(dm, typeSlot, 0, "DimensionMetadata index type");
    const fb::Table* t = table(dm, valueSlot, "DimensionMetadata index vector");
    if (!t) fail("sparse dimension without index vector");
    begin(t, "SparseIndexVector");
    std::vector<int> out;
    if (type == 1) {
      if (const auto* v = vec<std::int32_t>(t, 0, "Int32Vector")) out.assign(v->begin(), v->end());
    } else if (type == 2) {
      if (const auto* v = vec<std::uint16_t>(t, 0, "Uint16Vector")) out.assign(v->begin(), v->end());
    } else if (type == 3) {
      if (const auto* v = vec<std::uint8_t>(t, 0, "Uint8Vector")) out.assign(v->begin(), v->end());
    } else {
      fail("unknown sparse index vector type " + std::to_string(type));
    }
    end();
    return out;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  const std::string& file_;
  fb::Verifier verifier_;
};

std::string shapeText(const std::vector<int>& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? "," : "") + std::to_string(s[i]);
  return out + "]";
}

/// DENSIFY (docs/tflite.md "Constants folded at load"): walk the levels in traversal order; a
/// DENSE level multiplies the position by its size, a SPARSE_CSR level takes row pointers/column
/// indices.
std::vector<float> densify(const std::vector<float>& values, const Sparsity& sp,
                           const std::vector<int>& shape, Reader& r) {
  const std::size_t rank = shape.size();
  if (sp.traversal_order.size() != rank || sp.dims.size() != rank)
    r.fail("sparse constant with block maps or inconsistent metadata (rank " + std::to_string(rank) + ")");
  std::size_t total = 1;
  for (int d : shape) total *= static_cast<std::size_t>(d);
  std::vector<float> dense(total, 0.0f);
  std::vector<int> coords(rank, 0);
  std::vector<std::size_t> stride(rank, 1);
  for (std::size_t i = rank; i-- > 1;) stride[i - 1] = stride[i] * static_cast<std::size_t>(shape[i]);
  auto visit = [&](auto&& self, std::size_t level, std::size_t pos) -> void {
    if (level == rank) {
      if (pos >= values.size()) r.fail("sparse constant: value index out of range");
      std::size_t flat = 0;
      for (std::size_t i = 0; i < rank; ++i) flat += static_cast<std::size_t>(coords[i]) * stride[i];
      dense[flat] = values[pos];
      return;
    }
    const auto& dm = sp.dims[level];
    const auto dim = static_cast<std::size_t>(sp.traversal_order[level]);
    if (dim >= rank) r.fail("sparse constant: traversal order out of range");
    if (!dm.sparse) {
      for (int i = 0; i < dm.dense_size; ++i) {
        coords[dim] = i;
        self(self, level + 1, pos * static_cast<std::size_t>(dm.dense_size) + static_cast<std::size_t>(i));
      }
    } else {
      if (pos + 1 >= dm.segments.size()) r.fail("sparse constant: segment index out of range");
      for (int j = dm.segments[pos]; j < dm.segments[pos + 1]; ++j) {
        if (j < 0 || static_cast<std::size_t>(j) >= dm.indices.size()) r.fail("sparse constant: bad segment");
        const int c = dm.indices[static_cast<std::size_t>(j)];
        if (c < 0 || c >= shape[dim]) r.fail("sparse constant: index out of range");
        coords[dim] = c;
        self(self, level + 1, static_cast<std::size_t>(j));
      }
    }
  };
  visit(visit, 0, 0);
  return dense;
}

}  // namespace

namespace {
Model parseChecked(std::span<const std::uint8_t> bytes, const std::string& file);
}  // namespace

/// Every failure of the reader is a ModelError: a library exception (bad_alloc on an absurd size,
/// out_of_range from a container) is turned into one here, so no caller ever sees another type.
Model parseTfliteModel(std::span<const std::uint8_t> bytes, const std::string& file) {
  try {
    return parseChecked(bytes, file);
  } catch (const ModelError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw ModelError(file, "the model asks for more memory than is available");
  } catch (const std::exception& e) {
    throw ModelError(file, std::string("malformed model (") + e.what() + ")");
  }
}

namespace {

/// Model.operator_codes: max(deprecated_builtin_code, builtin_code) per code; custom ops are not
/// supported.
std::vector<int> operatorCodes(Reader& r, const fb::Table* root) {
  std::vector<int> codes;
  if (const auto* ocs = r.vec<fb::Offset<fb::Table>>(root, 1, "Model.operator_codes")) {
    for (fb::uoffset_t i = 0; i < ocs->size(); ++i) {
      const fb::Table* oc = ocs->Get(i);
      r.begin(oc, "OperatorCode");
      const int dep = r.scalar<std::int8_t>(oc, 0, 0, "OperatorCode.deprecated_builtin_code");
      const std::string custom = r.str(oc, 1, "OperatorCode.custom_code");
      const int code = r.scalar<std::int32_t>(oc, 3, 0, "OperatorCode.builtin_code");
      r.end();
      if (!custom.empty()) r.fail("custom operator '" + custom + "' is not supported");
      codes.push_back(std::max(dep, code));
    }
  }
  return codes;
}

struct BufferView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// Model.buffers: data only (offset/size are for > 2 GB models, not these).
std::vector<BufferView> buffersOf(Reader& r, const fb::Table* root) {
  std::vector<BufferView> buffers;
  if (const auto* bs = r.vec<fb::Offset<fb::Table>>(root, 4, "Model.buffers")) {
    for (fb::uoffset_t i = 0; i < bs->size(); ++i) {
      const fb::Table* b = bs->Get(i);
      r.begin(b, "Buffer");
      BufferView view;
      if (const auto* d = r.vec<std::uint8_t>(b, 0, "Buffer.data")) view = {d->data(), d->size()};
      const auto extOffset = r.scalar<std::uint64_t>(b, 1, 0, "Buffer.offset");
      r.end();
      if (extOffset != 0) r.fail("external buffers (offset/size) are not supported");
      buffers.push_back(view);
    }
  }
  return buffers;
}

/// A Tensor's SparsityParameters (block maps are not supported).
Sparsity sparsityOf(Reader& r, const fb::Table* sp) {
  r.begin(sp, "SparsityParameters");
  Sparsity s;
  s.traversal_order = r.ints(sp, 0, "SparsityParameters.traversal_order");
  if (!r.ints(sp, 1, "SparsityParameters.block_map").empty()) r.fail("block-sparse constants are not supported");
  if (const auto* dms = r.vec<fb::Offset<fb::Table>>(sp, 2, "SparsityParameters.dim_metadata")) {
    for (fb::uoffset_t k = 0; k < dms->size(); ++k) {
      const fb::Table* dm = dms->Get(k);
      r.begin(dm, "DimensionMetadata");
      Sparsity::Dim d;
      d.sparse = r.scalar<std::int8_t>(dm, 0, 0, "DimensionMetadata.format") == 1;
      d.dense_size = r.scalar<std::int32_t>(dm, 1, 0, "DimensionMetadata.dense_size");
      if (d.sparse) {
        d.segments = r.indexVector(dm, 2, 3);
        d.indices = r.indexVector(dm, 4, 5);
      }
      r.end();
      s.dims.push_back(std::move(d));
    }
  }
  r.end();
  return s;
}

/// One Tensor: shape, type, name, and its constant data (float16 widened to float); its sparsity
/// parameters, when it has them, into `sparsity`.
TensorInfo tensorOf(Reader& r, const fb::Table* t, const std::vector<BufferView>& buffers,
                    std::optional<Sparsity>& sparsity) {
  r.begin(t, "Tensor");
  TensorInfo info;
  info.shape = r.ints(t, 0, "Tensor.shape");
  const int type = r.scalar<std::int8_t>(t, 1, 0, "Tensor.type");
  const auto buffer = r.scalar<std::uint32_t>(t, 2, 0, "Tensor.buffer");
  info.name = r.str(t, 3, "Tensor.name");
  if (const fb::Table* sp = r.table(t, 6, "Tensor.sparsity")) sparsity = sparsityOf(r, sp);
  r.end();
  for (int d : info.shape)
    if (d <= 0) r.fail("tensor '" + info.name + "' has dynamic or empty shape " + shapeText(info.shape));
  switch (type) {
    case 0: info.type = TensorType::kFloat32; break;
    case 1: info.type = TensorType::kFloat16; break;
    case 2: info.type = TensorType::kInt32; break;
    default: r.fail("tensor '" + info.name + "' has unsupported type " + std::to_string(type));
  }
  if (buffer >= buffers.size() && buffer != 0) r.fail("tensor '" + info.name + "' names a missing buffer");
  if (buffer != 0 && buffers[buffer].size > 0) {
    const BufferView& b = buffers[buffer];
    const std::size_t width = info.type == TensorType::kFloat16 ? 2 : 4;
    const std::size_t count = b.size / width;
    if (b.size % width != 0 || (!sparsity && count != info.elements()))
      r.fail("tensor '" + info.name + "' buffer holds " + std::to_string(b.size) + " bytes for shape " +
             shapeText(info.shape));
    info.constant = true;
    if (info.type == TensorType::kInt32) {
      info.ints.resize(count);
      std::memcpy(info.ints.data(), b.data, b.size);
    } else if (info.type == TensorType::kFloat16) {
      info.values.resize(count);
      for (std::size_t k = 0; k < count; ++k) {
        std::uint16_t h;
        std::memcpy(&h, b.data + 2 * k, 2);
        info.values[k] = halfToFloat(h);
      }
    } else {
      info.values.resize(count);
      std::memcpy(info.values.data(), b.data, b.size);
    }
  }
  return info;
}

/// An Operator's builtin options, for the operators that have options dqmotion reads.
void readOptions(Reader& r, const fb::Table* opt, OpInfo& op) {
  r.begin(opt, "builtin options");
  switch (op.code) {
    case OpCode::kConv2D:
      op.padding = static_cast<Padding>(r.scalar<std::int8_t>(opt, 0, 0, "Conv2DOptions.padding"));
      op.stride_w = r.scalar<std::int32_t>(opt, 1, 0, "stride_w");
      op.stride_h = r.scalar<std::int32_t>(opt, 2, 0, "stride_h");
      op.activation = static_cast<Activation>(r.scalar<std::int8_t>(opt, 3, 0, "activation"));
      op.dilation_w = r.scalar<std::int32_t>(opt, 4, 1, "dilation_w");
      op.dilation_h = r.scalar<std::int32_t>(opt, 5, 1, "dilation_h");
      break;
    case OpCode::kDepthwiseConv2D:
      op.padding = static_cast<Padding>(r.scalar<std::int8_t>(opt, 0, 0, "padding"));
      op.stride_w = r.scalar<std::int32_t>(opt, 1, 0, "stride_w");
      op.stride_h = r.scalar<std::int32_t>(opt, 2, 0, "stride_h");
      op.depth_multiplier = r.scalar<std::int32_t>(opt, 3, 0, "depth_multiplier");
      op.activation = static_cast<Activation>(r.scalar<std::int8_t>(opt, 4, 0, "activation"));
      op.dilation_w = r.scalar<std::int32_t>(opt, 5, 1, "dilation_w");
      op.dilation_h = r.scalar<std::int32_t>(opt, 6, 1, "dilation_h");
      break;
    case OpCode::kMaxPool2D:
      op.padding = static_cast<Padding>(r.scalar<std::int8_t>(opt, 0, 0, "padding"));
      op.stride_w = r.scalar<std::int32_t>(opt, 1, 0, "stride_w");
      op.stride_h = r.scalar<std::int32_t>(opt, 2, 0, "stride_h");
      op.filter_w = r.scalar<std::int32_t>(opt, 3, 0, "filter_width");
      op.filter_h = r.scalar<std::int32_t>(opt, 4, 0, "filter_height");
      op.activation = static_cast<Activation>(r.scalar<std::int8_t>(opt, 5, 0, "activation"));
      break;
    case OpCode::kAdd:
    case OpCode::kMul:
      op.activation = static_cast<Activation>(r.scalar<std::int8_t>(opt, 0, 0, "activation"));
      break;
    case OpCode::kConcatenation:
      op.axis = r.scalar<std::int32_t>(opt, 0, 0, "axis");
      op.activation = static_cast<Activation>(r.scalar<std::int8_t>(opt, 1, 0, "activation"));
      break;
    case OpCode::kDepthToSpace: op.block_size = r.scalar<std::int32_t>(opt, 0, 0, "block_size"); break;
    case OpCode::kFullyConnected:
      op.activation = static_cast<Activation>(r.scalar<std::int8_t>(opt, 0, 0, "activation"));
      if (r.scalar<std::int8_t>(opt, 1, 0, "weights_format") != 0) r.fail("shuffled FC weights not supported");
      op.keep_num_dims = r.scalar<std::uint8_t>(opt, 2, 0, "keep_num_dims") != 0;
      break;
    case OpCode::kMean: op.keep_dims = r.scalar<std::uint8_t>(opt, 0, 0, "keep_dims") != 0; break;
    case OpCode::kStridedSlice:
      op.begin_mask = r.scalar<std::int32_t>(opt, 0, 0, "begin_mask");
      op.end_mask = r.scalar<std::int32_t>(opt, 1, 0, "end_mask");
      op.ellipsis_mask = r.scalar<std::int32_t>(opt, 2, 0, "ellipsis_mask");
      op.new_axis_mask = r.scalar<std::int32_t>(opt, 3, 0, "new_axis_mask");
      op.shrink_axis_mask = r.scalar<std::int32_t>(opt, 4, 0, "shrink_axis_mask");
      break;
    case OpCode::kReshape: op.new_shape = r.ints(opt, 0, "ReshapeOptions.new_shape"); break;
    case OpCode::kResizeBilinear:
      op.align_corners = r.scalar<std::uint8_t>(opt, 2, 0, "align_corners") != 0;
      op.half_pixel_centers = r.scalar<std::uint8_t>(opt, 3, 0, "half_pixel_centers") != 0;
      break;
    default: break;
  }
  r.end();
}

/// Operator `i`: its builtin code (one dqmotion runs), its tensors (checked against the model's
/// `nt` tensors) and its options.
OpInfo operatorOf(Reader& r, const fb::Table* o, fb::uoffset_t i, const std::vector<int>& codes, int nt) {
  static const std::set<int> known = {0, 2, 3, 4, 5, 6, 9, 14, 17, 18, 22, 23, 34, 40, 45, 54, 124};
  auto checkIndex = [&](int idx, bool optional, const char* what) {
    if ((idx == -1 && optional) || (idx >= 0 && idx < nt)) return;
    r.fail(std::string(what) + " refers to tensor " + std::to_string(idx) + " of " + std::to_string(nt));
  };
  r.begin(o, "Operator");
  OpInfo op;
  const auto opcodeIndex = r.scalar<std::uint32_t>(o, 0, 0, "Operator.opcode_index");
  if (opcodeIndex >= codes.size()) r.fail("operator " + std::to_string(i) + " has a bad opcode index");
  const int code = codes[opcodeIndex];
  if (!known.count(code))
    r.fail("operator " + std::to_string(i) + ": builtin operator " + std::to_string(code) + " is not supported");
  op.code = static_cast<OpCode>(code);
  op.inputs = r.ints(o, 1, "Operator.inputs");
  op.outputs = r.ints(o, 2, "Operator.outputs");
  for (int t : op.inputs) checkIndex(t, true, "operator input");
  for (int t : op.outputs) checkIndex(t, false, "operator output");
  if (const fb::Table* opt = r.table(o, 4, "Operator.builtin_options")) readOptions(r, opt, op);
  r.end();
  if (op.activation != Activation::kNone && op.activation != Activation::kRelu &&
      op.activation != Activation::kRelu6 && op.activation != Activation::kReluN1To1)
    r.fail(std::string(opName(op.code)) + ": unsupported fused activation");
  return op;
}

/// DENSIFY and DEQUANTIZE of a constant, folded at load (docs/tflite.md "Constants folded at
/// load"): the output tensor becomes the constant.
void foldConstant(Reader& r, const OpInfo& op, Model& model, const std::map<int, Sparsity>& sparsity) {
  if (op.inputs.size() != 1 || op.outputs.size() != 1 || op.inputs[0] < 0) r.fail("malformed DENSIFY/DEQUANTIZE");
  TensorInfo& in = model.tensors[static_cast<std::size_t>(op.inputs[0])];
  TensorInfo& out = model.tensors[static_cast<std::size_t>(op.outputs[0])];
  if (!in.constant) r.fail(std::string(opName(op.code)) + " of a non-constant tensor is not supported");
  if (op.code == OpCode::kDensify) {
    auto it = sparsity.find(op.inputs[0]);
    if (it == sparsity.end()) r.fail("DENSIFY of a tensor without sparsity parameters");
    out.values = densify(in.values, it->second, out.shape, r);
  } else {
    if (in.elements() != out.elements() || in.values.size() != out.elements())
      r.fail("DEQUANTIZE of a constant with mismatching size");
    out.values = in.values;
  }
  out.constant = true;
}

/// Dataflow: operators come in execution order (the TFLite schema's rule). Every non-constant
/// input is a graph input or written by an earlier operator; every output is written once, by one
/// operator, and is neither a constant nor a graph input; every graph output is written. XNNPACK
/// asserts (aborts) on a value with two producers, so this must hold before a graph is built.
void checkDataflow(Reader& r, const Model& model) {
  std::vector<char> written(model.tensors.size(), 0);
  for (int i : model.inputs) written[static_cast<std::size_t>(i)] = 1;
  for (std::size_t k = 0; k < model.ops.size(); ++k) {
    const auto& op = model.ops[k];
    const std::string where = std::string(opName(op.code)) + " (operator " + std::to_string(k) + ")";
    for (int t : op.inputs) {
      if (t < 0) continue;
      const auto& ti = model.tensors[static_cast<std::size_t>(t)];
      if (!ti.constant && !written[static_cast<std::size_t>(t)])
        r.fail(where + " reads tensor '" + ti.name + "' before any operator writes it");
    }
    for (int t : op.outputs) {
      const auto& ti = model.tensors[static_cast<std::size_t>(t)];
      if (ti.constant) r.fail(where + " writes the constant tensor '" + ti.name + "'");
      if (written[static_cast<std::size_t>(t)])
        r.fail(where + " writes tensor '" + ti.name + "', already a graph input or written by another operator");
      written[static_cast<std::size_t>(t)] = 1;
    }
  }
  for (int i : model.outputs)
    if (!written[static_cast<std::size_t>(i)] && !model.tensors[static_cast<std::size_t>(i)].constant)
      r.fail("graph output '" + model.tensors[static_cast<std::size_t>(i)].name + "' is never written");
}

/// The constants as the network will read them: a constant still sparse but never densified
/// would be read wrongly, and weights that are NaN or inf (float32 as stored, or after fp16 /
/// sparse folding) would turn every output into NaN: both are refused, naming the tensor
/// (design §6: bad input, clear error).
void checkConstants(Reader& r, const Model& model, const std::map<int, Sparsity>& sparsity) {
  for (const auto& [idx, sp] : sparsity) {
    (void)sp;
    for (const auto& op : model.ops)
      for (int t : op.inputs)
        if (t == idx) r.fail("sparse tensor '" + model.tensors[static_cast<std::size_t>(idx)].name + "' used without DENSIFY");
  }
  for (const auto& t : model.tensors) {
    const auto bad = std::find_if(t.values.begin(), t.values.end(), [](float v) { return !std::isfinite(v); });
    if (bad != t.values.end())
      r.fail("tensor '" + t.name + "' has non-finite values (element " +
             std::to_string(bad - t.values.begin()) + " is " + (std::isnan(*bad) ? "NaN" : "inf") + ")");
  }
}

Model parseChecked(std::span<const std::uint8_t> bytes, const std::string& file) {
  Reader r(bytes, file);
  Model model;
  model.file = file;
  const fb::Table* root = r.root();
  r.begin(root, "Model");
  const auto version = r.scalar<std::uint32_t>(root, 0, 0, "Model.version");
  if (version != 3) r.fail("unsupported TFLite schema version " + std::to_string(version));
  const std::vector<int> codes = operatorCodes(r, root);
  const std::vector<BufferView> buffers = buffersOf(r, root);

  const auto* subgraphs = r.vec<fb::Offset<fb::Table>>(root, 2, "Model.subgraphs");
  if (!subgraphs || subgraphs->size() != 1)
    r.fail("expected exactly one subgraph, found " + std::to_string(subgraphs ? subgraphs->size() : 0));
  const fb::Table* sg = subgraphs->Get(0);
  r.begin(sg, "SubGraph");
  std::map<int, Sparsity> sparsity;
  const auto* tensors = r.vec<fb::Offset<fb::Table>>(sg, 0, "SubGraph.tensors");
  if (!tensors) r.fail("subgraph without tensors");
  for (fb::uoffset_t i = 0; i < tensors->size(); ++i) {
    std::optional<Sparsity> sp;
    model.tensors.push_back(tensorOf(r, tensors->Get(i), buffers, sp));
    if (sp) sparsity[static_cast<int>(i)] = std::move(*sp);
  }
  const auto nt = static_cast<int>(model.tensors.size());
  model.inputs = r.ints(sg, 1, "SubGraph.inputs");
  model.outputs = r.ints(sg, 2, "SubGraph.outputs");
  for (int i : model.inputs)
    if (i < 0 || i >= nt) r.fail("subgraph input refers to tensor " + std::to_string(i) + " of " + std::to_string(nt));
  for (int i : model.outputs)
    if (i < 0 || i >= nt) r.fail("subgraph output refers to tensor " + std::to_string(i) + " of " + std::to_string(nt));
  const auto* ops = r.vec<fb::Offset<fb::Table>>(sg, 3, "SubGraph.operators");
  if (!ops) r.fail("subgraph without operators");
  for (fb::uoffset_t i = 0; i < ops->size(); ++i) {
    OpInfo op = operatorOf(r, ops->Get(i), i, codes, nt);
    if (op.code == OpCode::kDensify || op.code == OpCode::kDequantize)
      foldConstant(r, op, model, sparsity);
    else
      model.ops.push_back(std::move(op));
  }
  r.end();  // SubGraph
  r.end();  // Model
  checkDataflow(r, model);
  checkConstants(r, model, sparsity);
  return model;
}

}  // namespace

Model loadTfliteModel(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path.string(), "cannot open the model file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseTfliteModel(bytes, path.string());
}

}  // namespace dqm::vision
