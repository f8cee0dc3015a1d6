/* Publishes samples of wrong types on the request topics for S seconds:
 *   wrong_types_client DOMAIN SECONDS
 * The server must refuse or ignore them and keep running. Every call checked. */
#include "wrong_types.h"

#include <dds/dds.h>

#include <stdio.h>
#include <stdlib.h>

#define CHECK(rc, what)                                                    \
  do {                                                                     \
    if ((rc) < 0) {                                                        \
      fprintf(stderr, "wrong_types_client: %s: %s\n", what, dds_strretcode(rc)); \
      return 1;                                                            \
    }                                                                      \
  } while (0)

int main(int argc, char** argv) {
  if (argc != 3) { fprintf(stderr, "usage: wrong_types_client DOMAIN SECONDS\n"); return 2; }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const double seconds = atof(argv[2]);
  dds_entity_t p = dds_create_participant(domain, NULL, NULL);
  CHECK(p, "dds_create_participant");
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_entity_t ot = dds_create_topic(p, &autodrone_msg_OrderRequest_desc, "autodrone/order_request", NULL, NULL);
  CHECK(ot, "dds_create_topic autodrone/order_request");
  dds_entity_t ct = dds_create_topic(p, &autodrone_msg_CommandRequest_desc, "autodrone/command_request", NULL, NULL);
  CHECK(ct, "dds_create_topic autodrone/command_request");
  dds_entity_t ow = dds_create_writer(p, ot, qos, NULL);
  CHECK(ow, "dds_create_writer order");
  dds_entity_t cw = dds_create_writer(p, ct, qos, NULL);
  CHECK(cw, "dds_create_writer command");
  dds_delete_qos(qos);
  long sent = 0;
  const dds_time_t until = dds_time() + (dds_time_t)(seconds * 1e9);
  while (dds_time() < until) {
    autodrone_msg_OrderRequest o = {.client_id = (sent % 2) ? "" : "wrong-types"};
    CHECK(dds_write(ow, &o), "dds_write order");
    autodrone_msg_CommandRequest c = {.client_id = sent, .request_id = -1.5, .command = "stop"};
    CHECK(dds_write(cw, &c), "dds_write command");
    sent += 2;
    dds_sleepfor(DDS_MSECS(5));
  }
  dds_publication_matched_status_t om, cm;
  CHECK(dds_get_publication_matched_status(ow, &om), "matched order");
  CHECK(dds_get_publication_matched_status(cw, &cm), "matched command");
  printf("wrong types: %ld samples in %.0f s; the shorter OrderRequest matched %u reader(s), the mistyped CommandRequest %u\n", sent, seconds,
         om.total_count, cm.total_count);
  CHECK(dds_delete(p), "dds_delete");
  return 0;
}
