// `cinemesh keys init DIR`: the credentials of a secure team (DDS Security), made
// with the openssl command: a certificate authority, one identity per node signed by
// it, and the signed governance (authenticated peers only, everything encrypted,
// access control on every topic) and permissions (who may publish what). The folder
// stays on the operator's laptop; `cinemesh keys export DIR --for IDENTITY OUT`
// writes the bundle of one node, which is all that goes to its machine.

#include "commands.hpp"
#include "subprocess.hpp"

#include "cinemesh/common/topics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <vector>

namespace cinemesh::cli {
namespace {

namespace fs = std::filesystem;

struct KeysOptions {
  std::string dir;
  int drones = 16;
  int days = 365;
  bool force = false;
  std::string identity;  // export: whose bundle
  std::string out;       // export: where
};

/// Runs openssl with @p arguments; returns what it printed.
std::string openssl(const std::vector<std::string>& arguments) {
  std::vector<std::string> argv{"openssl"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return run_program(argv);
}

/// "2026-12-15T00:00:00" for now + @p days_from_now, UTC.
std::string iso_date(int days_from_now) {
  const std::time_t t = std::time(nullptr) + static_cast<std::time_t>(days_from_now) * 86400;
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

/// Every node of a team of @p drones: the bench, the master, the ground station (the
/// operator), and per drone its onboard process and standby planner.
std::vector<std::string> identities(int drones) {
  std::vector<std::string> names{"bench", "master", "ground"};
  for (int i = 0; i < drones; ++i) names.push_back(fmt::format("standby-{}", i));
  for (int i = 0; i < drones; ++i) names.push_back(dds::drone_partition(i));
  return names;
}

/// Authenticated peers only; discovery, liveliness and data encrypted; every topic
/// under read and write access control.
std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

/// The topics @p identity may publish: in the default partition, in any team's
/// ("team-*": the team-wide topics) and in its own (a drone's).
struct Publishes {
  std::vector<std::string> topics;
  std::vector<std::string> team_topics;
  std::vector<std::string> own_partition_topics;  // drones: state, trajectory, observations in "drone-I" only
};

Publishes publishes(const std::string& identity) {
  using namespace dds::topic;
  if (identity == "bench") return {{kClock, kHeartbeat, kTruth}, {}, {}};
  // Only the operator changes the settings and commands the mission.
  if (identity == "ground") return {{kHeartbeat}, {kOperator, kMissionCommand}, {}};
  if (identity == "master" || identity.rfind("standby-", 0) == 0) {
    return {{kHeartbeat}, {kPlan, kActor, kSettings, kMission, kCut, kTickDone}, {}};
  }
  return {{kHeartbeat}, {kTickDone}, {kDroneState, kTrajectory, kActorObservation, kCamera}};
}

std::string topics_xml(const std::vector<std::string>& topics) {
  std::string xml = "<topics>";
  for (const std::string& t : topics) xml += "<topic>" + t + "</topic>";
  return xml + "</topics>";
}

/// One grant per node: it may read every topic (default partition, the drones' and the
/// teams'), and publish only what publishes() lists; everything else is denied.
std::string permissions_xml(const std::vector<std::pair<std::string, std::string>>& subjects, int days) {
  std::string xml = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
)";
  const std::string domains = "<domains><id_range><min>0</min><max>230</max></id_range></domains>";
  for (const auto& [identity, subject] : subjects) {
    const Publishes p = publishes(identity);
    xml += fmt::format("    <grant name=\"{}\">\n      <subject_name>{}</subject_name>\n", identity, subject);
    xml += fmt::format("      <validity><not_before>{}</not_before><not_after>{}</not_after></validity>\n", iso_date(-1),
                       iso_date(days));
    xml += "      <allow_rule>\n        " + domains + "\n";
    xml += "        <publish>" + topics_xml(p.topics) + "</publish>\n";
    xml += "        <publish>" + topics_xml(p.team_topics) + "<partitions><partition>" + dds::kEveryTeamPartition +
           "</partition></partitions></publish>\n";
    if (!p.own_partition_topics.empty()) {
      xml += "        <publish>" + topics_xml(p.own_partition_topics) + "<partitions><partition>" + identity +
             "</partition></partitions></publish>\n";
    }
    xml += "        <subscribe><topics><topic>*</topic></topics></subscribe>\n";
    for (const char* every : {dds::kEveryDronePartition, dds::kEveryTeamPartition}) {
      xml += std::string("        <subscribe><topics><topic>*</topic></topics><partitions><partition>") + every +
             "</partition></partitions></subscribe>\n";
    }
    xml += "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n";
  }
  return xml + "  </permissions>\n</dds>\n";
}

/// Signs @p document with the CA (S/MIME, as DDS Security reads it) into @p signed_file.
void sign(const fs::path& dir, const fs::path& document, const fs::path& signed_file) {
  openssl({"smime", "-sign", "-text", "-in", document.string(), "-out", signed_file.string(), "-signer",
           (dir / "ca.pem").string(), "-inkey", (dir / "ca.key").string()});
}

}  // namespace

void make_keys(const fs::path& dir, int drones, int valid_days) {
  fs::create_directories(dir);
  const std::string key_type = "ec", curve = "ec_paramgen_curve:prime256v1";
  const std::string days = std::to_string(valid_days);
  std::cerr << "keys: certificate authority\n";
  openssl({"req", "-x509", "-newkey", key_type, "-pkeyopt", curve, "-nodes", "-keyout", (dir / "ca.key").string(), "-out",
           (dir / "ca.pem").string(), "-days", days, "-subj", "/O=cinemesh/CN=cinemesh CA"});
  fs::permissions(dir / "ca.key", fs::perms::owner_read | fs::perms::owner_write);
  std::vector<std::pair<std::string, std::string>> subjects;
  const std::vector<std::string> names = identities(drones);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    std::cerr << fmt::format("\rkeys: identity {}/{} ({})        ", k + 1, names.size(), name) << std::flush;
    const fs::path node = dir / name;
    fs::create_directories(node);
    openssl({"req", "-new", "-newkey", key_type, "-pkeyopt", curve, "-nodes", "-keyout", (node / "identity.key").string(),
             "-out", (node / "identity.csr").string(), "-subj", "/O=cinemesh/CN=" + name});
    fs::permissions(node / "identity.key", fs::perms::owner_read | fs::perms::owner_write);
    openssl({"x509", "-req", "-in", (node / "identity.csr").string(), "-CA", (dir / "ca.pem").string(), "-CAkey",
             (dir / "ca.key").string(), "-set_serial", std::to_string(k + 1), "-days", days, "-out",
             (node / "identity.pem").string()});
    fs::remove(node / "identity.csr");
    // The permissions must name the subject exactly as the plugin prints it.
    std::string subject = openssl({"x509", "-noout", "-subject", "-nameopt", "RFC2253", "-in", (node / "identity.pem").string()});
    subject = subject.substr(subject.find('=') + 1);
    while (!subject.empty() && (subject.back() == '\n' || subject.back() == ' ')) subject.pop_back();
    subjects.emplace_back(name, subject);
  }
  std::cerr << "\n";
  std::ofstream(dir / "governance.xml") << governance_xml();
  std::ofstream(dir / "permissions.xml") << permissions_xml(subjects, valid_days);
  sign(dir, dir / "governance.xml", dir / "governance.p7s");
  sign(dir, dir / "permissions.xml", dir / "permissions.p7s");
  std::cerr << fmt::format(
      "keys: wrote {}/: ca.pem, ca.key, governance.p7s, permissions.p7s and {} identities (bench, master, ground, "
      "standby-0..{}, drone-0..{}), valid {} days. The folder stays here; each node gets its own bundle: "
      "`cinemesh keys export {} --for IDENTITY OUT`\n",
      dir.string(), names.size(), drones - 1, drones - 1, valid_days, dir.string());
}

void export_keys(const fs::path& dir, const std::string& identity, const fs::path& out, bool force) {
  const std::vector<fs::path> shared{"ca.pem", "governance.p7s", "permissions.p7s"};
  for (const fs::path& file : shared) {
    if (!fs::is_regular_file(dir / file)) {
      throw std::runtime_error(fmt::format("keys: {} has no {}: is it a folder `cinemesh keys init` made?", dir.string(), file.string()));
    }
  }
  if (identity.empty() || identity.find('/') != std::string::npos || identity.front() == '.' ||
      !fs::is_regular_file(dir / identity / "identity.key")) {
    std::vector<std::string> known;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
      if (fs::is_regular_file(entry.path() / "identity.key")) known.push_back(entry.path().filename().string());
    }
    std::sort(known.begin(), known.end());
    throw std::runtime_error(fmt::format("keys: {} has no identity '{}' (it has: {})", dir.string(), identity, fmt::join(known, ", ")));
  }
  if (fs::exists(out) && !fs::is_directory(out)) throw std::runtime_error("keys: " + out.string() + " is a file, not a folder");
  if (fs::exists(out) && !fs::is_empty(out)) {
    if (!force) throw std::runtime_error("keys: " + out.string() + " is not empty; --force writes the bundle over it");
    fs::remove_all(out);
  }
  fs::create_directories(out / identity);
  fs::permissions(out, fs::perms::owner_all);
  for (const fs::path& file : shared) fs::copy_file(dir / file, out / file);
  fs::copy_file(dir / identity / "identity.pem", out / identity / "identity.pem");
  fs::copy_file(dir / identity / "identity.key", out / identity / "identity.key");
  fs::permissions(out / identity / "identity.key", fs::perms::owner_read | fs::perms::owner_write);
}

namespace {

int export_bundle(const KeysOptions& o) {
  export_keys(o.dir, o.identity, o.out, o.force);
  std::cerr << fmt::format("keys: wrote {}/ for {}: ca.pem, governance.p7s, permissions.p7s, {}/identity.pem and identity.key; "
                           "start the node there with --keys {}\n",
                           o.out, o.identity, o.identity, o.out);
  return 0;
}

int init_keys(const KeysOptions& o) {
  if (fs::exists(fs::path(o.dir) / "ca.pem") && !o.force) {
    throw std::runtime_error("keys: " + o.dir + " already holds a CA; --force makes new keys over it");
  }
  make_keys(o.dir, o.drones, o.days);
  return 0;
}

}  // namespace

Runner add_keys_command(CommandLine& app) {
  auto options = std::make_shared<KeysOptions>();
  CommandLine* keys = app.add_subcommand("keys", "DDS Security credentials for secure mode (--keys on every node, --secure on run)");
  keys->require_subcommand(1);
  CommandLine* init = keys->add_subcommand(
      "init", "Make a CA, one identity per node and the signed governance and permissions: only the master and the "
              "standby planners may publish plans and forecasts, the ground station the operator's settings, drone I only its own "
              "state and trajectory");
  init->add_option("dir", options->dir, "Folder to write the keys into")->required();
  init->add_option("--drones", options->drones, "Largest team the keys serve")->check(Check::range(1, 16))->capture_default_str();
  init->add_option("--days", options->days, "Validity of certificates and permissions")->check(Check::range(1, 3650))
      ->capture_default_str();
  init->add_flag("--force", options->force, "Overwrite the keys already in DIR");
  init->set_example("cinemesh keys init out/keys --drones 3 --days 30");
  CommandLine* exported = keys->add_subcommand(
      "export", "Write the bundle one node needs (the CA certificate, governance, permissions and that identity's "
                "certificate and private key, nothing else): what goes to its machine");
  exported->add_option("dir", options->dir, "The folder `cinemesh keys init` made")->required();
  exported->add_option("--for", options->identity, "The node's identity: bench, master, ground, standby-I or drone-I")->required();
  exported->add_option("out", options->out, "Folder to write the bundle into (missing or empty)")->required();
  exported->add_flag("--force", options->force, "Write over a folder that is not empty");
  exported->set_example("cinemesh keys export out/keys --for drone-0 out/bundles/drone-0");
  keys->set_example("cinemesh keys init out/keys --drones 3");
  return [options, init]() { return init->parsed() ? init_keys(*options) : export_bundle(*options); };
}

}  // namespace cinemesh::cli
