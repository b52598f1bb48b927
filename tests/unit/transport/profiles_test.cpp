// The XML profiles in deploy/dds load (Fast DDS rejects a whole file for one bad element) and
// say what their comments promise; ParticipantFactory applies them.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastrtps/types/TypesBase.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "mitl/base/error.hpp"
#include "participant_factory.hpp"

namespace mitl::transport {
namespace {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

std::string profile(const char* name) { return std::string(MITL_DDS_PROFILE_DIR) + "/" + name; }

/// A domain id unlikely to collide with parallel test processes.
int test_domain() { return 150 + static_cast<int>(::getpid() % 70); }

struct Expected {
  const char* file;
  const char* prefix;
  Duration_t lease;
  bool builtin_transports;
};

class ProfileFile : public ::testing::TestWithParam<Expected> {};

TEST_P(ProfileFile, LoadsAndSetsLeaseAndTransports) {
  const Expected& e = GetParam();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(profile(e.file)), ReturnCode_t::RETCODE_OK) << e.file;

  dds::DomainParticipantQos pq;
  ASSERT_EQ(factory->get_participant_qos_from_profile(std::string(e.prefix) + "_participant", pq),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(pq.wire_protocol().builtin.discovery_config.leaseDuration, e.lease);
  EXPECT_EQ(pq.transport().use_builtin_transports, e.builtin_transports);
  if (!e.builtin_transports) {
    EXPECT_EQ(pq.transport().user_transports.size(), 1u);
  }

  // Writer liveliness and data sharing come from the data_writer profile.
  dds::DomainParticipant* p = factory->create_participant(test_domain(), pq);
  ASSERT_NE(p, nullptr);
  dds::Publisher* pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);
  dds::DataWriterQos wq;
  ASSERT_EQ(pub->get_datawriter_qos_from_profile(std::string(e.prefix) + "_writer", wq), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(wq.liveliness().kind, dds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(wq.liveliness().lease_duration, e.lease);
  EXPECT_EQ(wq.data_sharing().kind(), dds::OFF);
  EXPECT_EQ(p->delete_contained_entities(), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(factory->delete_participant(p), ReturnCode_t::RETCODE_OK);
}

INSTANTIATE_TEST_SUITE_P(DeployDds, ProfileFile,
                         ::testing::Values(Expected{"default.xml", "mitl_default", Duration_t(2, 0), true},
                                           Expected{"udp_only.xml", "mitl_udp_only", Duration_t(2, 0), false},
                                           Expected{"short_lease.xml", "mitl_short_lease", Duration_t(1, 0), true}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

TEST(ParticipantFactory, UsesTheProfileGiven) {
  ParticipantFactory f(DdsConfig{test_domain(), profile("short_lease.xml"), std::chrono::milliseconds(2000),
                                 std::chrono::milliseconds(500), "", "", ""});
  EXPECT_EQ(f.profile_file(), profile("short_lease.xml"));
  ParticipantPtr p = f.create("mitl-profile-test");
  ASSERT_TRUE(p);
  // The participant really gets the file's default participant profile (Fast DDS 2.9.1 does not
  // refresh get_default_participant_qos() after loading a file; the factory works around it).
  EXPECT_EQ(p->get_qos().wire_protocol().builtin.discovery_config.leaseDuration, Duration_t(1, 0));
  EXPECT_EQ(p->get_qos().name().to_string(), "mitl-profile-test");
  dds::Publisher* pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);
  const dds::DataWriterQos q = f.writer_qos(*pub, TopicKind::Stream);
  EXPECT_EQ(q.liveliness().lease_duration, Duration_t(1, 0));  // from the profile
  // The semantics-critical settings are enforced whatever the profile says.
  EXPECT_EQ(q.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(q.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(q.history().kind, dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_GE(q.history().depth, 8);
  EXPECT_EQ(q.data_sharing().kind(), dds::OFF);
}

TEST(ParticipantFactory, UdpOnlyProfileDropsBuiltinTransports) {
  ParticipantFactory f(DdsConfig{test_domain(), profile("udp_only.xml"), std::chrono::milliseconds(2000),
                                 std::chrono::milliseconds(500), "", "", ""});
  ParticipantPtr p = f.create("mitl-udp-test");
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->get_qos().transport().use_builtin_transports);
  EXPECT_EQ(p->get_qos().transport().user_transports.size(), 1u);
}

TEST(ParticipantFactory, BuiltInQosWithoutProfile) {
  ::unsetenv(kProfileEnvVar);
  ParticipantFactory f(DdsConfig{test_domain(), "", std::chrono::milliseconds(2000), std::chrono::milliseconds(500), "", "", ""});
  EXPECT_TRUE(f.profile_file().empty());
  ParticipantPtr p = f.create("mitl-builtin-test");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->get_qos().wire_protocol().builtin.discovery_config.leaseDuration, Duration_t(2, 0));
  dds::Publisher* pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  ASSERT_NE(pub, nullptr);
  const dds::DataWriterQos stream = f.writer_qos(*pub, TopicKind::Stream);
  EXPECT_EQ(stream.liveliness().kind, dds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(stream.liveliness().lease_duration, Duration_t(2, 0));
  EXPECT_EQ(stream.liveliness().announcement_period, Duration_t(0, 500'000'000));
  const dds::DataWriterQos latched = f.writer_qos(*pub, TopicKind::Latched);
  EXPECT_EQ(latched.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(latched.history().depth, 1);
  // Readers request no lease: one would re-arm a timer for every sample received.
  dds::Subscriber* sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(sub, nullptr);
  EXPECT_EQ(f.reader_qos(*sub, TopicKind::Stream).liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite);
}

TEST(ParticipantFactory, SecurityNamesTheFileItLacks) {
  const auto dir = std::filesystem::temp_directory_path() / ("mitl-sec-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  DdsConfig c;
  c.security_dir = dir.string();
  c.security_identity = "R1";
  try {
    ParticipantFactory f(c);
    ADD_FAILURE() << "an empty security directory was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "ca.pem").string()), std::string::npos) << e.what();
  }
  for (const char* leaf : {"ca.pem", "governance.p7s", "R1.cert.pem", "R1.key.pem"}) std::ofstream(dir / leaf) << "x";
  try {
    ParticipantFactory f(c);
    ADD_FAILURE() << "a directory without R1's permissions was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("R1.permissions.p7s"), std::string::npos) << e.what();
  }
  c.security_identity.clear();
  EXPECT_THROW(ParticipantFactory{c}, InvalidArgument);
  std::filesystem::remove_all(dir);
}

TEST(ParticipantFactory, ProfileFromEnvironment) {
  ::setenv(kProfileEnvVar, profile("default.xml").c_str(), 1);
  ParticipantFactory f(DdsConfig{});
  ::unsetenv(kProfileEnvVar);
  EXPECT_EQ(f.profile_file(), profile("default.xml"));
}

TEST(ParticipantFactory, BadProfileFileThrows) {
  const auto path =
      std::filesystem::temp_directory_path() / ("mitl_bad_profile_" + std::to_string(::getpid()) + ".xml");
  {
    std::ofstream out(path);
    out << "<?xml version=\"1.0\"?>\n<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
           "<profiles><participant profile_name=\"mitl_bad\"><rtps><no_such_element/></rtps></participant>"
           "</profiles></dds>\n";
  }
  EXPECT_FALSE(load_profile_file(path.string()));
  EXPECT_THROW(ParticipantFactory(DdsConfig{0, path.string(), std::chrono::milliseconds(2000),
                                            std::chrono::milliseconds(500), "", "", ""}),
               InvalidArgument);
  EXPECT_THROW(ParticipantFactory(DdsConfig{0, "/nonexistent/mitl.xml", std::chrono::milliseconds(2000),
                                            std::chrono::milliseconds(500), "", "", ""}),
               InvalidArgument);
  std::filesystem::remove(path);
}

TEST(ParticipantFactory, BadLivelinessOrDomainThrows) {
  EXPECT_THROW(ParticipantFactory(DdsConfig{0, "", std::chrono::milliseconds(500), std::chrono::milliseconds(500), "", "", ""}),
               InvalidArgument);
  EXPECT_THROW(ParticipantFactory(DdsConfig{233, "", std::chrono::milliseconds(2000), std::chrono::milliseconds(500), "", "", ""}),
               InvalidArgument);
}

}  // namespace
}  // namespace mitl::transport
