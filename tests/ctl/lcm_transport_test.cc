// The LCM transport against a stand-in driver in this process: a reply to
// another client's request is ignored, the request carries what
// reg_request_t asks of a client, and silence is "no driver answered".
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "../driver/sim_process.h"
#include "vn/ctl/client.h"
#include "vn/ctl/transport.h"

namespace vn::ctl {
namespace {

using namespace std::chrono_literals;

// Answers every request on <prefix>_REG_REQ twice: first as if to another
// client (request_id + 1, value "wrong"), then to the asker (value "115200").
class StandInDriver {
 public:
  StandInDriver(const std::string& url, const std::string& prefix) : lcm_(url), prefix_(prefix) {
    lcm_.subscribe(prefix_ + "_REG_REQ", &StandInDriver::onRequest, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(20);
    });
  }
  ~StandInDriver() {
    stop_ = true;
    thread_.join();
  }
  reg_request_t last() {
    std::lock_guard lock(mutex_);
    return last_;
  }

 private:
  void onRequest(const lcm::ReceiveBuffer*, const std::string&, const reg_request_t* r) {
    {
      std::lock_guard lock(mutex_);
      last_ = *r;
    }
    reg_reply_t reply{};
    reply.op = r->op;
    reply.register_id = r->register_id;
    reply.ok = true;
    reply.result = reg_reply_t::RESULT_OK;
    reply.request_id = r->request_id + 1;
    reply.values = {"9600"};
    reply.field_names = {"BaudRate"};
    reply.n_values = 1;
    lcm_.publish(prefix_ + "_REG_REPLY", &reply);
    reply.request_id = r->request_id;
    reply.values = {"115200"};
    lcm_.publish(prefix_ + "_REG_REPLY", &reply);
  }
  lcm::LCM lcm_;
  std::string prefix_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  reg_request_t last_{};
};

TEST(LcmTransport, TakesOnlyTheReplyToItsOwnRequest) {
  const std::string url = driver::testing::uniqueLcm(45);
  StandInDriver driver(url, "UNIT");
  LcmOptions options;
  options.url = url;
  options.prefix = "UNIT";
  auto transport = LcmTransport::open(options);
  ASSERT_TRUE(transport) << transport.failure().message;
  Client client(**transport);
  auto baud = client.read(*protocol::findRegister(5));
  ASSERT_TRUE(baud) << baud.failure().message;
  EXPECT_EQ(baud->integer(std::size_t{0}), 115200);
  reg_request_t sent = driver.last();
  EXPECT_EQ(sent.op, reg_request_t::OP_READ);
  EXPECT_EQ(sent.register_id, 5);
  EXPECT_EQ(sent.client, "vnctl");
  EXPECT_EQ(sent.n_values, 0);
  // Unique across clients (reg_request_t): the pid in the high 32 bits.
  EXPECT_EQ(sent.request_id >> 32, static_cast<std::int64_t>(::getpid()));
  EXPECT_GT(sent.utime, 0);
  // A second request gets a new id.
  ASSERT_TRUE(client.read(*protocol::findRegister(5)));
  EXPECT_NE(driver.last().request_id, sent.request_id);
}

TEST(LcmTransport, SilenceIsNoDriverWithTheChannelNamed) {
  LcmOptions options;
  options.url = driver::testing::uniqueLcm(46);
  options.prefix = "NOBODY";
  auto transport = LcmTransport::open(options);
  ASSERT_TRUE(transport);
  reg_request_t r{};
  r.op = reg_request_t::OP_READ;
  r.register_id = 1;
  auto start = std::chrono::steady_clock::now();
  auto reply = (*transport)->exchange(r);
  auto waited = std::chrono::steady_clock::now() - start;
  ASSERT_FALSE(reply);
  EXPECT_EQ(reply.failure().exit, Exit::kNoDevice);
  EXPECT_NE(reply.failure().message.find("no driver answered on NOBODY_REG_REQ within 2 s"), std::string::npos)
      << reply.failure().message;
  EXPECT_GE(waited, 2s);
  EXPECT_LT(waited, 4s);
}

}  // namespace
}  // namespace vn::ctl
