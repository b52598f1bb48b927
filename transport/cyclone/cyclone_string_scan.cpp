#include "cyclone_string_scan.hpp"

#include <dds/dds.h>

#include <cstring>

namespace mitl::transport::cyclone {
namespace {

/// Instructions nest once per struct or sequence level; far deeper than idl/mitl.idl goes.
constexpr int kMaxDepth = 32;

[[nodiscard]] bool is_primitive(enum dds_stream_typecode t) {
  return t == DDS_OP_VAL_1BY || t == DDS_OP_VAL_2BY || t == DDS_OP_VAL_4BY || t == DDS_OP_VAL_8BY ||
         t == DDS_OP_VAL_BLN;
}

/// The size of primitive `t`.
[[nodiscard]] std::uint32_t size_of(enum dds_stream_typecode t) {
  switch (t) {
    case DDS_OP_VAL_2BY: return 2;
    case DDS_OP_VAL_4BY: return 4;
    case DDS_OP_VAL_8BY: return 8;
    default: return 1;
  }
}

class Scanner {
 public:
  Scanner(const unsigned char* data, std::size_t size, bool xcdr2, bool swap)
      : data_(data), size_(size), max_align_(xcdr2 ? 4 : 8), xcdr2_(xcdr2), swap_(swap) {}

  [[nodiscard]] bool found_nul() const { return nul_; }

  /// Walks the members from `ops` to their RTS; false when the data do not fit.
  bool members(const std::uint32_t* ops, int depth) {
    if (depth > kMaxDepth) return false;
    for (std::uint32_t insn = *ops; insn != DDS_OP_RTS; insn = *ops) {
      if (DDS_OP(insn) == DDS_OP_JSR) {
        if (!members(ops + DDS_OP_JUMP(insn), depth + 1)) return false;
        ++ops;
      } else if (DDS_OP(insn) == DDS_OP_ADR) {
        ops = member(insn, ops, depth);
        if (!ops) return false;
      } else {
        return false;  // DLC, PLC (appendable, mutable), key instructions: not in a @final type
      }
    }
    return true;
  }

 private:
  /// One ADR instruction; the next instruction, or nullptr.
  const std::uint32_t* member(std::uint32_t insn, const std::uint32_t* ops, int depth) {
    if (insn & DDS_OP_FLAG_OPT) return nullptr;
    const enum dds_stream_typecode type = DDS_OP_TYPE(insn);
    if (is_primitive(type)) return primitives(size_of(type), 1) ? ops + 2 : nullptr;
    switch (type) {
      case DDS_OP_VAL_STR: return string() ? ops + 2 : nullptr;
      case DDS_OP_VAL_BST: return string() ? ops + 3 : nullptr;
      case DDS_OP_VAL_SEQ:
      case DDS_OP_VAL_BSQ: return sequence(insn, ops, depth);
      case DDS_OP_VAL_EXT: {
        const std::uint32_t* sub = ops + DDS_OP_ADR_JSR(ops[2]);
        const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[2]);
        if ((insn & DDS_OP_FLAG_BASE) && sub[0] == DDS_OP_DLC) ++sub;  // as Cyclone: base members have no DHEADER
        return members(sub, depth + 1) ? ops + (jmp ? jmp : 3) : nullptr;
      }
      default: return nullptr;  // arrays, unions, enums, bitmasks
    }
  }

  const std::uint32_t* sequence(std::uint32_t insn, const std::uint32_t* ops, int depth) {
    const std::uint32_t bound_op = DDS_OP_TYPE(insn) == DDS_OP_VAL_BSQ ? 1 : 0;
    const enum dds_stream_typecode sub = DDS_OP_SUBTYPE(insn);
    // XCDR2 puts a DHEADER (byte length) before a sequence of non-primitive elements.
    std::uint32_t dheader = 0;
    if (xcdr2_ && !is_primitive(sub) && !u32(dheader)) return nullptr;
    std::uint32_t n = 0;
    if (!u32(n)) return nullptr;
    if (is_primitive(sub)) {
      // An empty sequence aligns nothing (Cyclone skips its elements' alignment too).
      return n == 0 || primitives(size_of(sub), n) ? ops + 2 + bound_op : nullptr;
    }
    switch (sub) {
      case DDS_OP_VAL_STR:
      case DDS_OP_VAL_BST:
        for (std::uint32_t i = 0; i < n; ++i) {
          if (!string()) return nullptr;
        }
        return ops + (sub == DDS_OP_VAL_STR ? 2 : 3) + bound_op;
      case DDS_OP_VAL_SEQ:
      case DDS_OP_VAL_BSQ:
      case DDS_OP_VAL_STU: {
        const std::uint32_t* elem = ops + DDS_OP_ADR_JSR(ops[3 + bound_op]);
        const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[3 + bound_op]);
        // Every element takes at least one byte: a count beyond the rest is no sample.
        if (n > size_ - off_) return nullptr;
        for (std::uint32_t i = 0; i < n; ++i) {
          if (!members(elem, depth + 1)) return nullptr;
        }
        return ops + (jmp ? jmp : 4 + bound_op);
      }
      default: return nullptr;
    }
  }

  bool align(std::uint32_t a) {
    if (a > max_align_) a = max_align_;
    const std::size_t aligned = (off_ + a - 1) & ~static_cast<std::size_t>(a - 1);
    if (aligned > size_) return false;
    off_ = aligned;
    return true;
  }

  bool primitives(std::uint32_t elem, std::uint32_t n) {
    if (!align(elem) || (size_ - off_) / elem < n) return false;
    off_ += static_cast<std::size_t>(elem) * n;
    return true;
  }

  bool u32(std::uint32_t& v) {
    if (!align(4) || size_ - off_ < 4) return false;
    std::memcpy(&v, data_ + off_, 4);
    if (swap_) v = __builtin_bswap32(v);
    off_ += 4;
    return true;
  }

  /// A CDR string: a length that counts the terminating NUL, then that many bytes.
  bool string() {
    std::uint32_t len = 0;
    if (!u32(len) || len == 0 || size_ - off_ < len || data_[off_ + len - 1] != 0) return false;
    if (std::memchr(data_ + off_, 0, len - 1) != nullptr) nul_ = true;
    off_ += len;
    return true;
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t off_ = 0;  ///< from the start of the data: CDR aligns relative to it
  std::uint32_t max_align_;
  bool xcdr2_;
  bool swap_;
  bool nul_ = false;
};

/// The instruction walk of scannable(), without data: every sequence taken as non-empty.
bool ops_known(const std::uint32_t* ops, int depth) {
  if (depth > kMaxDepth) return false;
  for (std::uint32_t insn = *ops; insn != DDS_OP_RTS; insn = *ops) {
    if (DDS_OP(insn) == DDS_OP_JSR) {
      if (!ops_known(ops + DDS_OP_JUMP(insn), depth + 1)) return false;
      ++ops;
      continue;
    }
    if (DDS_OP(insn) != DDS_OP_ADR || (insn & DDS_OP_FLAG_OPT)) return false;
    const enum dds_stream_typecode type = DDS_OP_TYPE(insn);
    if (is_primitive(type) || type == DDS_OP_VAL_STR) {
      ops += 2;
    } else if (type == DDS_OP_VAL_BST) {
      ops += 3;
    } else if (type == DDS_OP_VAL_EXT) {
      const std::uint32_t* sub = ops + DDS_OP_ADR_JSR(ops[2]);
      if ((insn & DDS_OP_FLAG_BASE) && sub[0] == DDS_OP_DLC) ++sub;
      if (!ops_known(sub, depth + 1)) return false;
      const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[2]);
      ops += jmp ? jmp : 3;
    } else if (type == DDS_OP_VAL_SEQ || type == DDS_OP_VAL_BSQ) {
      const std::uint32_t bound_op = type == DDS_OP_VAL_BSQ ? 1 : 0;
      const enum dds_stream_typecode sub = DDS_OP_SUBTYPE(insn);
      if (is_primitive(sub) || sub == DDS_OP_VAL_STR) {
        ops += 2 + bound_op;
      } else if (sub == DDS_OP_VAL_BST) {
        ops += 3 + bound_op;
      } else if (sub == DDS_OP_VAL_SEQ || sub == DDS_OP_VAL_BSQ || sub == DDS_OP_VAL_STU) {
        if (!ops_known(ops + DDS_OP_ADR_JSR(ops[3 + bound_op]), depth + 1)) return false;
        const std::uint32_t jmp = DDS_OP_ADR_JMP(ops[3 + bound_op]);
        ops += jmp ? jmp : 4 + bound_op;
      } else {
        return false;
      }
    } else {
      return false;
    }
  }
  return true;
}

}  // namespace

StringScan scan_strings(const std::uint32_t* ops, const unsigned char* payload, std::size_t size) {
  if (size < 4) return StringScan::Unreadable;
  // Encapsulation identifier, big-endian in the header's first two bytes: 0x0000/0x0001 plain
  // CDR (XCDR1) big/little endian, 0x0006/0x0007 plain CDR2 (XCDR2). Cyclone rewrites received
  // data to native byte order and says so here.
  if (payload[0] != 0) return StringScan::Unreadable;
  const unsigned kind = payload[1] >> 1;
  if (kind != 0 && kind != 3) return StringScan::Unreadable;  // PL_CDR, D_CDR2, PL_CDR2: not @final
  const bool little = (payload[1] & 1) != 0;
  const bool swap = little != (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__);
  Scanner s(payload + 4, size - 4, kind == 3, swap);
  if (!s.members(ops, 0)) return StringScan::Unreadable;
  return s.found_nul() ? StringScan::EmbeddedNul : StringScan::Clean;
}

bool scannable(const std::uint32_t* ops) { return ops_known(ops, 0); }

}  // namespace mitl::transport::cyclone
