/// \file dds_pingpong.cpp
/// dds_pingpong: round-trip latency of Fast DDS between two processes, with the QoS the
/// transport uses for observations and decisions (TopicKind::Stream: reliable, volatile,
/// keep-last 32). This process (role ping) forks/execs itself with --role pong; ping writes
/// "mitl/ping", pong echoes every sample on "mitl/pong". Prints median and p99 round trip per
/// payload size. Not a ctest: numbers depend on the machine.
///
///   dds_pingpong [--count 2000] [--warmup 200] [--domain 77] [--profile deploy/dds/udp_only.xml]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"

namespace {
namespace dds = eprosima::fastdds::dds;
using mitl::transport::ParticipantFactory;
using mitl::transport::TopicKind;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kStop = 0xFFFFFFFFu;

struct Args {
  std::string role = "ping";
  int domain = 77;
  int count = 2000;
  int warmup = 200;
  std::string profile;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const std::string v = argv[i + 1];
    if (k == "--role") a.role = v;
    else if (k == "--domain") a.domain = std::stoi(v);
    else if (k == "--count") a.count = std::stoi(v);
    else if (k == "--warmup") a.warmup = std::stoi(v);
    else if (k == "--profile") a.profile = v;
    else {
      std::fprintf(stderr, "dds_pingpong: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

/// One participant with a writer on `out` and a reader on `in`, both of type Ping.
class Endpoint final : public dds::DataReaderListener {
 public:
  Endpoint(const ParticipantFactory& factory, const std::string& name, const std::string& out, const std::string& in,
           bool echo)
      : echo_(echo) {
    participant_ = factory.create(name);
    dds::TypeSupport type(new mitl_wire::PingPubSubType());
    type->auto_fill_type_information(false);
    type->auto_fill_type_object(false);
    type.register_type(participant_.get());
    auto* pub = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    auto* sub = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    auto* out_topic = participant_->create_topic(out, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* in_topic = participant_->create_topic(in, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    writer_ = pub->create_datawriter(out_topic, factory.writer_qos(*pub, TopicKind::Stream));
    reader_ = sub->create_datareader(in_topic, factory.reader_qos(*sub, TopicKind::Stream), this,
                                     dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
    if (!writer_ || !reader_) throw mitl::transport::TransportError("dds_pingpong: cannot create endpoints");
  }
  ~Endpoint() override {
    reader_->set_listener(nullptr);
    participant_.reset();
  }

  void on_data_available(dds::DataReader* reader) override {
    mitl_wire::Ping sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (echo_ && sample.seq() != kStop) writer_->write(&sample);
      std::lock_guard lock(mutex_);
      last_seq_ = sample.seq();
      cv_.notify_all();
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    std::lock_guard lock(mutex_);
    peer_writers_ = s.current_count;
    if (s.current_count > 0) peer_seen_ = true;
    cv_.notify_all();
  }

  void send(std::uint32_t seq, const std::vector<std::uint8_t>& payload) {
    mitl_wire::Ping p;
    p.seq(seq);
    p.payload(payload);
    writer_->write(&p);
  }

  /// Waits until a sample with `seq` arrived; false on timeout.
  bool wait_for(std::uint32_t seq, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return last_seq_ == seq; });
  }

  /// Pong: waits until ping says stop or its writer goes away.
  void serve() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return last_seq_ == kStop || (peer_seen_ && peer_writers_ == 0); });
  }

 private:
  bool echo_;
  mitl::transport::ParticipantPtr participant_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint32_t last_seq_ = 0;
  int peer_writers_ = 0;
  bool peer_seen_ = false;
};

mitl::transport::DdsConfig config(const Args& a) {
  mitl::transport::DdsConfig c;
  c.domain_id = a.domain;
  c.profile_file = a.profile;
  return c;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

int run_ping(const Args& a, const char* self) {
  ParticipantFactory factory(config(a));
  Endpoint ep(factory, "mitl-ping", "mitl/ping", "mitl/pong", false);

  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const std::string domain = std::to_string(a.domain);
    std::vector<const char*> argv{self, "--role", "pong", "--domain", domain.c_str()};
    if (!a.profile.empty()) {
      argv.push_back("--profile");
      argv.push_back(a.profile.c_str());
    }
    argv.push_back(nullptr);
    ::execv(self, const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }

  // Volatile topics do not replay: ping until the first echo proves both directions matched.
  std::uint32_t seq = 1;
  ep.send(seq, {});
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while (!ep.wait_for(seq, std::chrono::milliseconds(100))) {
    if (Clock::now() > give_up) {
      std::fprintf(stderr, "dds_pingpong: pong never answered\n");
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      return 1;
    }
    ep.send(++seq, {});
  }

  std::printf("dds_pingpong: %d round trips per size (after %d warm-up), transport: %s, domain %d\n", a.count,
              a.warmup, a.profile.empty() ? "built-in (SHM + UDPv4)" : a.profile.c_str(), a.domain);
  std::printf("%10s %12s %12s\n", "payload", "median_us", "p99_us");
  for (std::size_t size : {std::size_t{64}, std::size_t{1024}, std::size_t{4096}}) {
    const std::vector<std::uint8_t> payload(size, 0xA5);
    std::vector<double> rtt;
    rtt.reserve(static_cast<std::size_t>(a.count));
    for (int i = 0; i < a.warmup + a.count; ++i) {
      ++seq;
      const auto t0 = Clock::now();
      ep.send(seq, payload);
      if (!ep.wait_for(seq, std::chrono::seconds(5))) {
        std::fprintf(stderr, "dds_pingpong: lost round trip %u\n", seq);
        break;
      }
      const auto t1 = Clock::now();
      if (i >= a.warmup) rtt.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    if (rtt.empty()) continue;
    std::printf("%8zu B %12.1f %12.1f\n", size, percentile(rtt, 0.5), percentile(rtt, 0.99));
  }
  std::fflush(stdout);
  ep.send(kStop, {});
  int status = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (::waitpid(child, &status, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      break;
    }
    ::usleep(10'000);
  }
  return 0;
}

int run_pong(const Args& a) {
  ParticipantFactory factory(config(a));
  Endpoint ep(factory, "mitl-pong", "mitl/pong", "mitl/ping", true);
  ep.serve();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  try {
    if (a.role == "pong") return run_pong(a);
    // execv needs a path; /proc/self/exe is this very binary even when started via $PATH.
    static char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
    if (n <= 0) return 1;
    self[n] = '\0';
    return run_ping(a, self);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_pingpong: %s\n", e.what());
    return 1;
  }
}
