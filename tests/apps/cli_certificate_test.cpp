// `certify --out CERT.json` and `codegen --certificate CERT.json`
// (solvers/certify/certificate_file.h) as separate processes: the stored proof gives the header
// codegen writes when it proves itself, for the built-in model and a model file; a proof of another
// V or other dynamics, a corrupt file and a level that is not certified are refused with one stderr
// line naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/apps/cli_runner.h"

namespace lyapkit {
namespace {

using namespace lyapkit::test;

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// Expects exit 1 and one stderr line holding every one of `parts`.
void expect_refused(const std::string& args, const std::vector<std::string>& parts) {
  const RunResult r = run_lyapkit(args);
  EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
  EXPECT_EQ(line_count(r.err), 1) << args << "\n" << r.err;
  for (const std::string& part : parts)
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": no '" << part << "' in " << r.err;
}

// The header of `codegen ARGS` written to `dir`/`name`, and codegen's JSON.
struct Header {
  nlohmann::json json;
  std::string text;
};
Header codegen(const TempDir& dir, const std::string& args, const std::string& name) {
  Header h;
  h.json = run_json("codegen " + args + " --out " + quoted(dir.file(name)) + " --json");
  h.text = read_text(dir.file(name));
  return h;
}

// A stored proof: `certify MODEL --out DIR/FILE`, certified; codegen's Zubov header from it
// (`reused`) is the header codegen proves itself (`proved`), at the stored level.
struct StoredProof {
  std::string cert;  // the file, quoted
  nlohmann::json certify;
  Header reused, proved;
};
void reuse_stored_proof(const TempDir& dir, const std::string& model, const std::string& file,
                        StoredProof& s) {
  s.cert = quoted(dir.file(file));
  s.certify = run_json("certify" + model + " --out " + s.cert + " --json");
  ASSERT_TRUE(s.certify.at("certified").get<bool>());
  s.reused = codegen(dir, "--method zubov" + model + " --certificate " + s.cert, "reused.h");
  s.proved = codegen(dir, "--method zubov" + model, "proved.h");
  EXPECT_EQ(s.reused.text, s.proved.text);
  EXPECT_EQ(s.reused.json.at("certified_level"), s.certify.at("c_certified"));
}

TEST(CliCertificate, BuiltInHeaderFromTheStoredProofIsTheProvedOne) {
  const TempDir dir;
  StoredProof s;
  ASSERT_NO_FATAL_FAILURE(reuse_stored_proof(dir, "", "cert.json", s));
  const std::string& cert = s.cert;
  const Header &reused = s.reused, &proved = s.proved;
  EXPECT_EQ(reused.json.at("certified_level"), proved.json.at("certified_level"));
  EXPECT_EQ(reused.json.at("decision"), "certified");
  // ATRM: its own certificate, and not Zubov's.
  const std::string atrm = quoted(dir.file("atrm.json"));
  run_json("certify --method atrm --out " + atrm + " --json");
  EXPECT_EQ(codegen(dir, "--method atrm --certificate " + atrm, "a1.h").text,
            codegen(dir, "--method atrm", "a2.h").text);
  expect_refused(
      "codegen --method atrm --certificate " + cert + " --out " + quoted(dir.file("x.h")),
      {"codegen --certificate", dir.file("cert.json").string(), "another V"});
}

TEST(CliCertificate, ModelFileHeaderFromTheStoredProofIsTheProvedOne) {
  const TempDir dir;
  StoredProof s;
  reuse_stored_proof(dir, " --model smib", "smib.json", s);
}

TEST(CliCertificate, AProofOfAnotherVOrOtherDynamicsIsRefused) {
  const TempDir dir;
  const std::string cert = quoted(dir.file("cert.json"));
  const std::string smib = quoted(dir.file("smib.json"));
  run_json("certify --out " + cert + " --json");
  run_json("certify --model smib --out " + smib + " --json");
  const std::string out = " --out " + quoted(dir.file("x.h"));
  const std::string file = dir.file("cert.json").string();
  expect_refused("codegen --method zubov --degree 14 --certificate " + cert + out,
                 {"codegen --certificate", file, "another V"});
  expect_refused("codegen --method zubov --phi 1,0,0.5 --certificate " + cert + out,
                 {file, "another V"});
  expect_refused("codegen --method zubov --double --certificate " + cert + out,
                 {file, "another V"});
  expect_refused("codegen --method zubov --set Ki=50 --certificate " + cert + out,
                 {file, "other dynamics"});
  expect_refused("codegen --method zubov --model smib --set D=0.2 --certificate " + smib + out,
                 {dir.file("smib.json").string(), "other dynamics"});
  expect_refused("codegen --method zubov --model vanderpol --certificate " + smib + out,
                 {dir.file("smib.json").string(), "other dynamics"});
  expect_refused("codegen --method zubov --model smib --certificate " + cert + out,
                 {file, "other dynamics"});
  expect_refused("codegen --method zubov --uncertified --certificate " + cert + out,
                 {"--certificate and --uncertified"});
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.h")));
}

TEST(CliCertificate, ACorruptFileIsRefusedNamingTheField) {
  const TempDir dir;
  const std::filesystem::path good = dir.file("cert.json");
  run_json("certify --model smib --out " + quoted(good) + " --json");
  const nlohmann::json j = nlohmann::json::parse(read_text(good));
  const auto refused = [&](const nlohmann::json& bad, const std::string& what) {
    write_text(dir.file("bad.json"), bad.dump());
    expect_refused("codegen --method zubov --model smib --certificate " +
                       quoted(dir.file("bad.json")) + " --out " + quoted(dir.file("x.h")),
                   {"codegen --certificate", dir.file("bad.json").string(), what});
  };
  nlohmann::json bad = j;
  bad.erase("c_certified");
  refused(bad, "field 'c_certified' is missing");
  bad = j;
  bad["c_certified"] = -1.0;
  refused(bad, "field 'c_certified' must be a finite number > 0");
  bad = j;
  bad["cells"] = j.at("cells").get<std::string>().substr(1);
  refused(bad, "field 'cells'");
  bad = j;
  bad["cells"] = std::string(j.at("cells").get<std::string>().size(), '0');
  refused(bad, "field 'cells'");
  bad = j;
  bad["grid"]["h"][0] = 0.0;
  refused(bad, "grid: field 'h'");
  bad = j;
  bad["grid"]["n"] = nlohmann::json::array({3});
  refused(bad, "grid: fields 'min', 'h' and 'n'");
  bad = j;
  bad["format"] = "something else";
  refused(bad, "field 'format'");
  bad = j;
  bad["v_fingerprint"] = 7;
  refused(bad, "field 'v_fingerprint' must be a string");
  bad = j;
  bad["v_fingerprint"] = "fnv1a64:0000000000000000";
  refused(bad, "another V");
  const std::string text = read_text(good);
  write_text(dir.file("bad.json"), text.substr(0, text.size() / 2));
  expect_refused("codegen --method zubov --model smib --certificate " +
                     quoted(dir.file("bad.json")) + " --out " + quoted(dir.file("x.h")),
                 {dir.file("bad.json").string(), "not JSON"});
  expect_refused("codegen --method zubov --model smib --certificate " +
                     quoted(dir.file("missing.json")) + " --out " + quoted(dir.file("x.h")),
                 {dir.file("missing.json").string(), "cannot read"});
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.h")));
}

TEST(CliCertificate, NoCertifiedLevelWritesNoFileAndStdoutIsRefused) {
  const TempDir dir;
  const RunResult r =
      run_lyapkit("certify --level 3 --no-search --json --out " + quoted(dir.file("cert.json")));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("certify --out: no level is certified"), std::string::npos) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).at("certified").get<bool>());
  EXPECT_FALSE(std::filesystem::exists(dir.file("cert.json")));
  // Not onto stdout, where --json prints.
  expect_refused("certify --model smib --out /dev/stdout --json", {"--out /dev/stdout is stdout"});
}

}  // namespace
}  // namespace lyapkit
