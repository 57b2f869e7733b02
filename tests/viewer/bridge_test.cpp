// The viewer's Foxglove protocol without sockets or DDS: what each client is sent, which topics
// must be read, and the malformed requests it answers with a status instead of failing.
#include <afford/viewer/bridge.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace {

namespace vw = afford::viewer;
using Json = nlohmann::json;

struct Recorder : vw::ClientSink {
  std::vector<std::pair<vw::ClientId, Json>> texts;
  std::vector<std::pair<vw::ClientId, std::string>> data;
  void send_text(vw::ClientId c, std::string t) override { texts.emplace_back(c, Json::parse(t)); }
  void send_data(vw::ClientId c, uint32_t, std::string f) override {
    data.emplace_back(c, std::move(f));
  }
  Json last(vw::ClientId c) const {
    for (auto it = texts.rbegin(); it != texts.rend(); ++it)
      if (it->first == c) return it->second;
    return {};
  }
};

vw::Channel channel(const std::string& topic) {
  return {0, topic, "cdr", "afford::msg::Pose", "module afford { };", "omgidl"};
}

TEST(Foxglove, MessageDataFrameIsLittleEndian) {
  const uint8_t payload[] = {0xaa, 0xbb};
  const auto f = vw::message_data(0x01020304, 0x1122334455667788ull, payload, 2);
  ASSERT_EQ(f.size(), vw::kMessageDataHeader + 2);
  const std::string expected("\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11\xaa\xbb", 15);
  EXPECT_EQ(f, expected);
}

TEST(Foxglove, MalformedRequestsAreUnsupportedWithTheReason) {
  const auto why = [](const char* text) {
    const auto r = vw::parse_client_text(text);
    return std::holds_alternative<vw::Unsupported>(r) ? std::get<vw::Unsupported>(r).why
                                                      : std::string("accepted");
  };
  EXPECT_EQ(why("not json"), "not a JSON object");
  EXPECT_EQ(why(R"({"x": 1})"), "no 'op'");
  EXPECT_NE(why(R"({"op": "subscribe"})").find("'subscriptions' must be an array"),
            std::string::npos);
  EXPECT_NE(why(R"({"op": "subscribe", "subscriptions": [{"id": -1, "channelId": 1}]})")
                .find("out of the uint32 range"),
            std::string::npos);
  EXPECT_NE(why(R"({"op": "subscribe", "subscriptions": [{"id": 1}]})").find("'channelId'"),
            std::string::npos);
  EXPECT_NE(why(R"({"op": "unsubscribe", "subscriptionIds": ["a"]})").find("uint32"),
            std::string::npos);
  EXPECT_NE(why(R"({"op": "setParameters"})").find("not served"), std::string::npos);
  EXPECT_EQ(why(R"({"op": "unsubscribe", "subscriptionIds": [3]})"), "accepted");
}

TEST(Bridge, ClientsGetInfoChannelsAndTheirSubscriptionsOnly) {
  Recorder r;
  vw::Bridge b(r, "test", "s1");
  int wanted_changes = 0;
  b.set_on_wanted_changed([&] { ++wanted_changes; });
  b.offer({channel("a"), channel("b")});
  b.open(1);
  ASSERT_EQ(r.texts.size(), 2u);
  EXPECT_EQ(r.texts[0].second["op"], "serverInfo");
  EXPECT_EQ(r.texts[1].second["op"], "advertise");
  ASSERT_EQ(r.texts[1].second["channels"].size(), 2u);
  const auto id_a = r.texts[1].second["channels"][0]["id"].get<uint32_t>();
  EXPECT_EQ(r.texts[1].second["channels"][0]["schemaEncoding"], "omgidl");

  b.on_text(
      1, Json{{"op", "subscribe"}, {"subscriptions", {{{"id", 9}, {"channelId", id_a}}}}}.dump());
  EXPECT_EQ(b.wanted_topics(), std::set<std::string>{"a"});
  EXPECT_EQ(wanted_changes, 1);
  const uint8_t cdr[] = {0, 1, 0, 0, 42};
  b.deliver("a", 7, cdr, sizeof cdr);
  b.deliver("b", 7, cdr, sizeof cdr);  // no one watches b
  ASSERT_EQ(r.data.size(), 1u);
  EXPECT_EQ(r.data[0].second, vw::message_data(9, 7, cdr, sizeof cdr));

  // A second subscription id for the same id is refused with a status; an unknown channel too.
  b.on_text(
      1, Json{{"op", "subscribe"}, {"subscriptions", {{{"id", 9}, {"channelId", id_a}}}}}.dump());
  EXPECT_EQ(r.last(1)["op"], "status");
  EXPECT_NE(r.last(1)["message"].get<std::string>().find("in use"), std::string::npos);
  b.on_text(1, R"({"op": "subscribe", "subscriptions": [{"id": 3, "channelId": 999}]})");
  EXPECT_NE(r.last(1)["message"].get<std::string>().find("no channel 999"), std::string::npos);

  b.on_text(1, R"({"op": "unsubscribe", "subscriptionIds": [9]})");
  EXPECT_TRUE(b.wanted_topics().empty());
  EXPECT_EQ(wanted_changes, 2);
}

TEST(Bridge, ChannelsThatGoAreUnadvertisedAndComeBackUnderTheirId) {
  Recorder r;
  vw::Bridge b(r, "test", "s1");
  b.offer({channel("a")});
  b.open(1);
  const auto id = r.texts[1].second["channels"][0]["id"].get<uint32_t>();
  b.on_text(1,
            Json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", id}}}}}.dump());
  b.offer({});
  EXPECT_EQ(r.last(1), (Json{{"op", "unadvertise"}, {"channelIds", {id}}}));
  EXPECT_TRUE(b.wanted_topics().empty()) << "its subscriptions end with it";
  b.offer({channel("a")});
  EXPECT_EQ(r.last(1)["channels"][0]["id"], id);
  b.close(1);
  b.deliver("a", 1, nullptr, 0);
  EXPECT_TRUE(r.data.empty());
}

}  // namespace
