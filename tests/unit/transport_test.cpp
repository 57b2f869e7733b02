#include <afford/core/rate_meter.hpp>
#include <afford/core/transport.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

namespace {

struct EnvGuard {
  explicit EnvGuard(std::initializer_list<const char*> names) : names_(names) {
    for (auto n : names_) ::unsetenv(n);
  }
  ~EnvGuard() {
    for (auto n : names_) ::unsetenv(n);
  }
  std::vector<const char*> names_;
};

TEST(Transport, DefaultIsLocalhostOnly) {
  EnvGuard g{"AFFORD_TRANSPORT", "AFFORD_INTERFACES", "AFFORD_PEERS", "AFFORD_SHM_SEGMENT_MB"};
  const auto t = afford::TransportOptions::from_environment();
  EXPECT_TRUE(t.shm);
  EXPECT_TRUE(t.udp);
  EXPECT_EQ(t.interfaces, std::vector<std::string>{"127.0.0.1"});
  EXPECT_TRUE(t.peers.empty());
}

TEST(Transport, EnvironmentOverridesAndErrors) {
  EnvGuard g{"AFFORD_TRANSPORT", "AFFORD_INTERFACES", "AFFORD_PEERS", "AFFORD_SHM_SEGMENT_MB",
             "AFFORD_DOMAIN"};
  ::setenv("AFFORD_TRANSPORT", "udp", 1);
  ::setenv("AFFORD_INTERFACES", "10.1.0.1, 127.0.0.1", 1);
  ::setenv("AFFORD_PEERS", "10.1.0.2,10.1.0.3:7412", 1);
  ::setenv("AFFORD_SHM_SEGMENT_MB", "16", 1);
  auto t = afford::TransportOptions::from_environment();
  EXPECT_FALSE(t.shm);
  EXPECT_EQ(t.interfaces, (std::vector<std::string>{"10.1.0.1", "127.0.0.1"}));
  EXPECT_EQ(t.peers.size(), 2u);
  EXPECT_EQ(t.shm_segment_bytes, 16u << 20);
  ::setenv("AFFORD_TRANSPORT", "tcp", 1);
  EXPECT_THROW(afford::TransportOptions::from_environment(), std::invalid_argument);
  ::setenv("AFFORD_TRANSPORT", "shm", 1);
  ::setenv("AFFORD_INTERFACES", "eth0", 1);
  EXPECT_THROW(afford::TransportOptions::from_environment(), std::invalid_argument);
  ::setenv("AFFORD_INTERFACES", "127.0.0.1", 1);
  ::setenv("AFFORD_PEERS", "10.0.0.1:99999", 1);
  EXPECT_THROW(afford::TransportOptions::from_environment(), std::invalid_argument);
  ::setenv("AFFORD_DOMAIN", "233", 1);
  EXPECT_THROW(afford::domain_id_from_environment(), std::invalid_argument);
  ::setenv("AFFORD_DOMAIN", "12", 1);
  EXPECT_EQ(afford::domain_id_from_environment(), 12);
}

TEST(Transport, AGivenEnvironmentWinsOverTheProcesses) {
  EnvGuard g{"AFFORD_TRANSPORT", "AFFORD_PEERS", "AFFORD_DOMAIN"};
  ::setenv("AFFORD_TRANSPORT", "shm", 1);
  ::setenv("AFFORD_DOMAIN", "7", 1);
  const std::map<std::string, std::string> vars{{"AFFORD_TRANSPORT", "udp"},
                                                {"AFFORD_PEERS", "10.2.0.1"}};
  const afford::EnvLookup env = [&vars](const char* k) -> const char* {
    const auto it = vars.find(k);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
  const auto t = afford::TransportOptions::from_environment(env);
  EXPECT_FALSE(t.shm);
  EXPECT_TRUE(t.udp);
  EXPECT_EQ(t.peers, std::vector<std::string>{"10.2.0.1"});
  EXPECT_EQ(afford::domain_id_from_environment(env), 0) << "unset in the given environment";
  EXPECT_EQ(afford::domain_id_from_environment(), 7);
  EXPECT_TRUE(afford::TransportOptions::from_environment().shm)
      << "the process environment is untouched";
}

TEST(RateMeter, PeriodicArrivals) {
  afford::RateMeter m(100);
  for (int i = 0; i < 50; ++i) m.add(int64_t{i} * 10'000'000);  // 100 Hz
  const auto s = m.stats();
  EXPECT_NEAR(s.rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(s.stddev_period_s, 0.0, 1e-9);
  EXPECT_EQ(s.samples, 50u);
}

}  // namespace
