// The explorer's server under load (issue 13 acceptance): 200 mixed requests from 8 concurrent
// clients, bad ones included; nothing fails besides the expected 400s, and the server is alive
// and answering afterwards.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "apps/explorer/serve_process.h"

namespace lyapkit::test {
namespace {

using explorer::ServeProcess;

struct Case {
  std::string query;
  int status;  // the expected answer
};

TEST(ServeLoad, TwoHundredMixedRequestsFromEightClients) {
  ServeProcess server(LYAPKIT_BIN);
  ASSERT_GT(server.port(), 0);
  const std::vector<Case> mix = {
      {"/api/zubov?degree=4&phi=1,0,0.05", 200},
      {"/api/zubov?degree=6&phi=1,0,0.05&set=Ki=120", 200},
      {"/api/zubov?degree=8", 200},
      {"/api/zubov?degree=10&double=", 200},
      {"/api/ablm?approx=ray", 200},
      {"/api/ablm?approx=trapezoid&set=Xc=0.24", 200},
      {"/api/model?set=Xc=0.24", 200},
      {"/api/models", 200},
      {"/api/sd?set=Xc=0.36", 200},
      {"/api/simulate?from=0.8,4&degree=6", 200},
      {"/api/codegen?method=zubov&degree=4&lang=c", 200},
      {"/", 200},
      {"/api/zubov?degree=99", 400},
      {"/api/zubov?out=/tmp/lyapkit_load.h", 400},
      {"/api/model?set=Ic=5", 400},
      {"/api/model?set=Ki=abc", 400},
      {"/api/nope", 400},
      {"/api/ablm?approx=bogus", 400},
  };
  constexpr int kClients = 8, kRequests = 200;
  std::atomic<int> next{0}, unexpected{0}, bad_requests{0};
  std::vector<std::string> failures(kClients);
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      auto client = server.client();
      for (int k; (k = next++) < kRequests;) {
        const Case& item = mix[static_cast<std::size_t>(k * 7 + c) % mix.size()];
        const auto res = client.Get(item.query);
        if (res && res->status == item.status) {
          if (item.status == 400) ++bad_requests;
          continue;
        }
        ++unexpected;
        failures[c] += item.query + " -> " + (res ? std::to_string(res->status) : "no answer") +
                       (res ? " " + res->body.substr(0, 200) : "") + "\n";
      }
    });
  for (auto& t : clients) t.join();
  std::string all;
  for (const auto& f : failures) all += f;
  EXPECT_EQ(unexpected.load(), 0) << all;
  EXPECT_GT(bad_requests.load(), 0);  // the mix did send bad requests
  EXPECT_TRUE(server.alive());
  auto client = server.client();
  const auto after = client.Get("/api/model?set=Xc=0.6");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

}  // namespace
}  // namespace lyapkit::test
