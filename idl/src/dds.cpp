#include "autodrone/dds/dds.hpp"

#include <filesystem>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>

namespace autodrone::dds {

dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    throw Error(std::string(what) + ": " + dds_strretcode(rc) + " (the permissions of this participant's --secure set do not grant it)", rc);
  if (rc < 0) throw Error(std::string(what) + ": " + dds_strretcode(rc), rc);
  return rc;
}

void Entity::reset() {
  if (handle_ > 0) (void)dds_delete(handle_);
  handle_ = 0;
}

Qos::Qos() : q_(dds_create_qos()) {
  if (!q_) throw Error("dds_create_qos: out of memory", DDS_RETCODE_OUT_OF_RESOURCES);
}
Qos::~Qos() {
  if (q_) dds_delete_qos(q_);
}

Qos Qos::sensor_data(int32_t depth) {
  Qos q;
  dds_qset_reliability(q.q_, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q.q_, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.q_, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}
Qos Qos::latched(int32_t depth) {
  Qos q;
  dds_qset_reliability(q.q_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q.q_, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.q_, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}
Qos Qos::reliable(int32_t depth) {
  Qos q;
  dds_qset_reliability(q.q_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q.q_, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.q_, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}
Qos Qos::reliable_keep_all(int32_t max_samples) {
  Qos q;
  // max_blocking_time 0: a full history makes dds_write return TIMEOUT at
  // once instead of stalling the caller (the server queues and retries).
  dds_qset_reliability(q.q_, DDS_RELIABILITY_RELIABLE, 0);
  dds_qset_durability(q.q_, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q.q_, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q.q_, max_samples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

namespace {
// A domain may be created once per process; participants on it share it.
std::mutex domains_mutex;
std::set<dds_domainid_t> domains_created;
}  // namespace

namespace {
std::string& security_folder() {
  static std::string dir;
  return dir;
}
}  // namespace

void use_security(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) {
    security_folder().clear();
    return;
  }
  if (!fs::is_directory(dir)) throw Error("--secure " + dir + ": not a folder (make one with: bash tools/autodrone.sh pki OUT)", DDS_RETCODE_BAD_PARAMETER);
  for (const char* f : kSecurityFiles)
    if (!fs::is_regular_file(fs::path(dir) / f)) throw Error("--secure " + dir + ": " + f + " is missing (a set holds identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem, key.pem)", DDS_RETCODE_BAD_PARAMETER);
  security_folder() = fs::absolute(dir).lexically_normal().string();
}

const std::string& security_dir() { return security_folder(); }

Participant::Participant(dds_domainid_t domain, std::string_view extra_config) {
  if (domain > 232) throw Error("domain " + std::to_string(domain) + ": must be 0..232", DDS_RETCODE_BAD_PARAMETER);
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const bool have_uri = uri != nullptr && *uri != '\0';
  if (!have_uri || !extra_config.empty()) {
    std::lock_guard lock(domains_mutex);
    if (!domains_created.count(domain)) {
      // A configuration is a comma-separated list of files and XML fragments,
      // later ones overriding earlier ones.
      std::string config = have_uri ? std::string(uri) : std::string(loopback_config());
      if (!extra_config.empty()) config.append(",").append(extra_config);
      domain_ = Entity(check(dds_create_domain(domain, config.c_str()), "dds_create_domain " + std::to_string(domain)));
      domains_created.insert(domain);
    }
  }
  const std::string& sec = security_folder();
  if (sec.empty()) {
    participant_ = Entity(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant on domain " + std::to_string(domain)));
    return;
  }
  // The security plugins and this participant's set, as QoS properties.
  Qos qos;
  auto file = [&](const char* f) { return "file:" + sec + "/" + f; };
  const std::string plugins = AUTODRONE_DDS_SECURITY_PLUGINS;
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.library.path", plugins + "/libdds_security_auth.so"}, {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},       {"dds.sec.crypto.library.path", plugins + "/libdds_security_crypto.so"},
      {"dds.sec.crypto.library.init", "init_crypto"},                     {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", plugins + "/libdds_security_ac.so"}, {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},     {"dds.sec.auth.identity_ca", file("identity_ca.pem")},
      {"dds.sec.auth.identity_certificate", file("cert.pem")},            {"dds.sec.auth.private_key", file("key.pem")},
      {"dds.sec.access.permissions_ca", file("permissions_ca.pem")},      {"dds.sec.access.governance", file("governance.p7s")},
      {"dds.sec.access.permissions", file("permissions.p7s")}};
  for (const auto& [name, value] : props) dds_qset_prop(qos.get(), name, value.c_str());
  const dds_entity_t p = dds_create_participant(domain, qos.get(), nullptr);
  if (p < 0)
    throw Error("dds_create_participant on domain " + std::to_string(domain) + " with DDS Security from " + sec + ": " + dds_strretcode(p) +
                    " (the set was refused: a certificate not signed by its CA, a signature that does not verify, or permissions for another subject)",
                p);
  participant_ = Entity(p);
}

WaitSet::WaitSet(const Participant& p) : waitset_(check(dds_create_waitset(p.get()), "dds_create_waitset")) {}

void WaitSet::add(dds_entity_t reader) {
  Entity cond(check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition"));
  check(dds_waitset_attach(waitset_.get(), cond.get(), cond.get()), "dds_waitset_attach");
  conditions_.push_back(std::move(cond));
}

int WaitSet::wait(std::chrono::nanoseconds timeout) {
  // A deadline computed a moment ago may already have passed: never negative.
  return check(dds_waitset_wait(waitset_.get(), nullptr, 0, std::max<std::int64_t>(0, timeout.count())), "dds_waitset_wait");
}

bool wait_for_matched_publication(dds_entity_t writer, uint32_t n, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    dds_publication_matched_status_t st{};
    check(dds_get_publication_matched_status(writer, &st), "dds_get_publication_matched_status");
    if (st.current_count >= n) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool wait_for_data(dds_entity_t reader, std::chrono::milliseconds timeout) {
  const dds_entity_t participant = check(dds_get_participant(reader), "dds_get_participant");
  Entity ws(check(dds_create_waitset(participant), "dds_create_waitset"));
  Entity cond(check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition"));
  check(dds_waitset_attach(ws.get(), cond.get(), 0), "dds_waitset_attach");
  return check(dds_waitset_wait(ws.get(), nullptr, 0, DDS_MSECS(std::max<std::int64_t>(0, timeout.count()))), "dds_waitset_wait") > 0;
}

}  // namespace autodrone::dds
