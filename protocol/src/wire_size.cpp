#include "mitl/protocol/wire_size.hpp"

#include <string>
#include <vector>

namespace mitl::protocol {
namespace {

/// Plain CDR layout: each primitive aligned to its own size, counted from the end of the
/// encapsulation header; strings and sequences are a 4-byte length and their elements (a
/// string also its NUL).
class CdrSize {
 public:
  void primitive(std::size_t bytes) {
    at_ = (at_ + bytes - 1) / bytes * bytes;
    at_ += bytes;
  }
  void string(const std::string& s) {
    primitive(4);
    at_ += s.size() + 1;
  }
  void octets(std::size_t n) {
    primitive(4);
    at_ += n;
  }
  template <class T, class Each>
  void sequence(const std::vector<T>& v, Each each) {
    primitive(4);
    for (const T& e : v) each(*this, e);
  }
  void cell() {
    primitive(4);
    primitive(4);
  }
  void radio(const wire::Radio& r) {
    primitive(2);
    primitive(2);
    primitive(4);
    primitive(1);
    primitive(4);
    sequence(r.requests, [](CdrSize& c, const wire::Request& q) {
      c.primitive(2);
      c.primitive(2);
      c.string(q.formula);
    });
    octets(r.accepted.size());
  }
  [[nodiscard]] std::size_t total() const { return 4 + at_; }  // + encapsulation

 private:
  std::size_t at_ = 0;
};

}  // namespace

std::size_t serialized_size(const wire::Observation& o) {
  CdrSize c;
  c.primitive(2);
  c.primitive(4);
  c.cell();
  c.primitive(4);
  for (std::size_t i = 0; i < o.linked.size(); ++i) c.primitive(2);
  c.sequence(o.inbox, [](CdrSize& s, const wire::Radio& r) { s.radio(r); });
  c.primitive(1);
  c.primitive(8);
  c.octets(o.proof.size());
  c.octets(o.nonce.size());
  c.sequence(o.tasks, [](CdrSize& s, const std::string& t) { s.string(t); });
  return c.total();
}

std::size_t serialized_size(const wire::Decision& d) {
  CdrSize c;
  c.primitive(2);
  c.primitive(4);
  c.cell();
  c.sequence(d.outbox, [](CdrSize& s, const wire::Radio& r) { s.radio(r); });
  c.primitive(8);
  c.sequence(d.reports, [](CdrSize& s, const wire::Report& r) {
    s.primitive(1);
    s.primitive(1);
    s.string(r.mission);
    s.sequence(r.requests, [](CdrSize& t, const std::string& q) { t.string(q); });
    s.sequence(r.outcomes, [](CdrSize& t, const wire::Outcome& o) {
      t.primitive(1);
      t.primitive(1);
      t.string(o.detail);
    });
  });
  c.primitive(4);
  c.sequence(d.moves, [](CdrSize& s, const wire::Move&) {
    s.primitive(4);
    s.cell();
  });
  return c.total();
}

std::size_t serialized_size(const wire::Status& st) {
  CdrSize c;
  c.primitive(2);
  c.primitive(4);
  c.primitive(1);
  c.primitive(4);
  c.octets(st.proof.size());
  c.primitive(1);
  c.octets(st.nonce.size());
  c.octets(st.answers.size());
  return c.total();
}

}  // namespace mitl::protocol
