// No private key, certificate or signed permissions document is committed: DDS Security material
// is made at deploy time by deploy/security/make-security.sh (tests make theirs in a temporary
// folder). Scans every file git tracks (or, without git, the source tree minus build folders) for
// PEM/PKCS#7 blocks and for the file names such material usually has.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

namespace flydar {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> tracked_files(const std::string& root) {
  std::vector<std::string> files;
  const std::string cmd = "git -C '" + root + "' ls-files -z 2>/dev/null";
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    std::string cur;
    for (int c; (c = std::fgetc(p)) != EOF;) {
      if (c == 0) {
        files.push_back(cur);
        cur.clear();
      } else {
        cur += static_cast<char>(c);
      }
    }
    ::pclose(p);
  }
  if (!files.empty()) return files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.rfind("build", 0) == 0 || name == ".git" || name == "node_modules")) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files.push_back(fs::relative(it->path(), root).string());
  }
  return files;
}

// What makes a file look like key or certificate material; empty if nothing.
std::string secret_marker(const std::string& path, const std::string& text) {
  static const std::array<const char*, 9> suffixes = {".pem", ".key", ".p12", ".pfx", ".p7s", ".crt", ".der", ".csr", ".jks"};
  for (const char* s : suffixes) {
    if (path.size() >= std::string(s).size() && path.ends_with(s)) return std::string("file name ends in ") + s;
  }
  // A PEM block: its BEGIN line, then a line of base64 (so prose naming the format is not flagged).
  if (text.find("-----BEGIN ") == std::string::npos) return {};
  static const std::regex pem("-----BEGIN ((RSA |EC |ENCRYPTED |OPENSSH )?PRIVATE KEY|CERTIFICATE( REQUEST)?|PKCS7)-----\r?\n"
                              "[A-Za-z0-9+/=]{40,}");
  std::smatch m;
  if (std::regex_search(text, m, pem)) return "contains a " + m[1].str() + " PEM block";
  return {};
}

TEST(NoSecretsCommitted, NoKeyOrCertificateInTheTree) {
  const std::string root = FLYDAR_SOURCE_DIR;
  const auto files = tracked_files(root);
  ASSERT_GT(files.size(), 100u) << "could not list the source tree";
  std::vector<std::string> found;
  for (const auto& f : files) {
    std::ifstream in(root + "/" + f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (auto why = secret_marker(f, text); !why.empty()) found.push_back(f + ": " + why);
  }
  std::printf("scanned %zu files\n", files.size());
  for (const auto& f : found) ADD_FAILURE() << "looks like key/certificate material: " << f;
}

TEST(NoSecretsCommitted, TheScannerRecognisesKeyMaterial) {
  const std::string b64 = "MIIEvQIBADANBgkqhkiG9w0BAQEFAASCBKcwggSjAgEAAoIBAQC7\n";
  EXPECT_FALSE(secret_marker("deploy/x.txt", "-----BEGIN PRIVATE KEY-----\n" + b64).empty());
  EXPECT_FALSE(secret_marker("a/b", "x\n-----BEGIN EC PRIVATE KEY-----\r\n" + b64).empty());
  EXPECT_FALSE(secret_marker("a/b", "-----BEGIN CERTIFICATE-----\n" + b64).empty());
  EXPECT_FALSE(secret_marker("a/b", "-----BEGIN PKCS7-----\n" + b64).empty());
  EXPECT_TRUE(secret_marker("a/b", "prose: a -----BEGIN CERTIFICATE----- line comes first").empty());
  EXPECT_FALSE(secret_marker("a/identity_ca.pem", "").empty());
  EXPECT_FALSE(secret_marker("ids/slam/permissions.p7s", "").empty());
  EXPECT_TRUE(secret_marker("deploy/security/make-security.sh", "openssl req -new -key key.pem").empty());
  EXPECT_TRUE(secret_marker("README.md", "the key (key.pem) stays on the host").empty());
}

}  // namespace
}  // namespace flydar
