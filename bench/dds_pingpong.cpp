/// \file dds_pingpong.cpp
/// dds_pingpong: round-trip latency between two processes over DDS, with the QoS the transport
/// uses for observations and decisions (TopicKind::Stream: reliable, volatile, keep-last 32).
/// Each side runs on Fast DDS or Cyclone DDS (--ping-vendor, --pong-vendor; --vendor sets
/// both), so that Fast DDS <-> Fast DDS, Cyclone <-> Cyclone and the mixed pairings are
/// measured alike. This process (role ping) forks/execs itself with --role pong; ping writes
/// "mitl/ping", pong echoes every sample on "mitl/pong". Prints median and p99 round trip per
/// payload size. Not a ctest: numbers depend on the machine.
///
///   dds_pingpong [--count 2000] [--warmup 200] [--domain 77] [--ping-vendor fastdds|cyclone]
///                [--pong-vendor fastdds|cyclone] [--vendor fastdds|cyclone]
///                [--profile deploy/dds/udp_only.xml] [--cyclone-config deploy/dds/cyclone.xml]
#include <algorithm>
#include <chrono>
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
#include <memory>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"
#include "pingpong_endpoint.hpp"
#ifdef MITL_HAVE_CYCLONE
#include "cyclone_pingpong.hpp"
#endif

namespace {
namespace dds = eprosima::fastdds::dds;
using mitl::transport::ParticipantFactory;
using mitl::transport::TopicKind;
using Clock = std::chrono::steady_clock;

using mitl::bench::kPingStop;
using mitl::bench::PingEndpoint;

struct Args {
  std::string role = "ping";
  int domain = 77;
  int count = 2000;
  int warmup = 200;
  std::string profile;         ///< Fast DDS XML profile
  std::string cyclone_config;  ///< Cyclone DDS XML configuration
  std::string ping_vendor = "fastdds";
  std::string pong_vendor = "fastdds";
};

std::string vendor(const std::string& option, const std::string& v) {
  if (v != "fastdds" && v != "cyclone") {
    std::fprintf(stderr, "dds_pingpong: %s %s: expected fastdds or cyclone\n", option.c_str(), v.c_str());
    std::exit(2);
  }
  return v;
}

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
    else if (k == "--cyclone-config") a.cyclone_config = v;
    else if (k == "--ping-vendor") a.ping_vendor = vendor(k, v);
    else if (k == "--pong-vendor") a.pong_vendor = vendor(k, v);
    else if (k == "--vendor") a.ping_vendor = a.pong_vendor = vendor(k, v);
    else {
      std::fprintf(stderr, "dds_pingpong: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  return a;
}

/// A Fast DDS participant with a writer on `out` and a reader on `in`, both of type Ping.
class FastDdsEndpoint final : public PingEndpoint, public dds::DataReaderListener {
 public:
  FastDdsEndpoint(const ParticipantFactory& factory, const std::string& name, const std::string& out,
                  const std::string& in, bool echo)
      : echo_(echo) {
    participant_ = factory.create(name);
    dds::TypeSupport type(new mitl_wire::PingPubSubType());
    type->auto_fill_type_information(false);
    type->auto_fill_type_object(false);
    // The run's readers preallocate their history at the type's size (issue 20): for the
    // unbounded payload of Ping that is fastddsgen's 100 elements, too small for the sizes
    // measured here. Seq, length, the largest payload and CDR padding.
    type->m_typeSize = std::max<std::uint32_t>(type->m_typeSize, 4 + 4 + 4096 + 8);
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
  ~FastDdsEndpoint() override {
    reader_->set_listener(nullptr);
    participant_.reset();
  }

  void on_data_available(dds::DataReader* reader) override {
    mitl_wire::Ping sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (echo_ && sample.seq() != kPingStop) writer_->write(&sample);
      received(sample.seq());
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    writers_matched(s.current_count);
  }

  void send(std::uint32_t seq, const std::vector<std::uint8_t>& payload) override {
    mitl_wire::Ping p;
    p.seq(seq);
    p.payload(payload);
    writer_->write(&p);
  }

 private:
  bool echo_;
  mitl::transport::ParticipantPtr participant_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

mitl::transport::DdsConfig config(const Args& a) {
  mitl::transport::DdsConfig c;
  c.domain_id = a.domain;
  c.profile_file = a.profile;
  c.cyclone_config = a.cyclone_config;
  return c;
}

/// The endpoint of one side on `vendor`. A Fast DDS endpoint keeps its participant, which
/// does not need the factory afterwards.
std::unique_ptr<PingEndpoint> make_endpoint(const std::string& vendor, const Args& a, const std::string& name,
                                            const std::string& out, const std::string& in, bool echo) {
  if (vendor == "cyclone") {
#ifdef MITL_HAVE_CYCLONE
    return mitl::bench::make_cyclone_ping_endpoint(config(a), name, out, in, echo);
#else
    throw mitl::transport::TransportError("this build has no Cyclone DDS (configure with -DMITL_WITH_CYCLONE=ON)");
#endif
  }
  const ParticipantFactory factory(config(a));
  return std::make_unique<FastDdsEndpoint>(factory, name, out, in, echo);
}

std::string describe_transport(const Args& a) {
  std::string fastdds = a.profile.empty() ? "Fast DDS built-in (SHM + UDPv4)" : "Fast DDS " + a.profile;
  std::string cyclone = a.cyclone_config.empty() ? "Cyclone built-in (UDPv4)" : "Cyclone " + a.cyclone_config;
  if (a.ping_vendor == a.pong_vendor) return a.ping_vendor == "fastdds" ? fastdds : cyclone;
  return fastdds + " / " + cyclone;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

int run_ping(const Args& a, const char* self) {
  const std::unique_ptr<PingEndpoint> endpoint =
      make_endpoint(a.ping_vendor, a, "mitl-ping", "mitl/ping", "mitl/pong", false);
  PingEndpoint& ep = *endpoint;

  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const std::string domain = std::to_string(a.domain);
    std::vector<const char*> argv{self, "--role", "pong", "--domain", domain.c_str(), "--pong-vendor",
                                  a.pong_vendor.c_str()};
    if (!a.profile.empty()) {
      argv.push_back("--profile");
      argv.push_back(a.profile.c_str());
    }
    if (!a.cyclone_config.empty()) {
      argv.push_back("--cyclone-config");
      argv.push_back(a.cyclone_config.c_str());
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
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) {
      std::fprintf(stderr, "dds_pingpong: pong (%s) exited before answering (status %d)\n", a.pong_vendor.c_str(),
                   status);
      return 1;
    }
    if (Clock::now() > give_up) {
      std::fprintf(stderr, "dds_pingpong: pong never answered\n");
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      return 1;
    }
    ep.send(++seq, {});
  }

  std::printf("dds_pingpong: %d round trips per size (after %d warm-up), ping %s, pong %s, transport: %s, domain %d\n",
              a.count, a.warmup, a.ping_vendor.c_str(), a.pong_vendor.c_str(), describe_transport(a).c_str(), a.domain);
  std::printf("%10s %12s %12s\n", "payload", "median_us", "p99_us");
  bool lost = false;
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
        lost = true;
        break;
      }
      const auto t1 = Clock::now();
      if (i >= a.warmup) rtt.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    if (rtt.empty()) continue;
    std::printf("%8zu B %12.1f %12.1f\n", size, percentile(rtt, 0.5), percentile(rtt, 0.99));
  }
  std::fflush(stdout);
  ep.send(kPingStop, {});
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
  return lost ? 1 : 0;
}

int run_pong(const Args& a) {
  const std::unique_ptr<PingEndpoint> ep =
      make_endpoint(a.pong_vendor, a, "mitl-pong", "mitl/pong", "mitl/ping", true);
  ep->serve();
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
