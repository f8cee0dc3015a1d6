/* A subscriber built only from the ROS 2 definitions (tests/dds/ros2_reference),
 * with the QoS a ROS 2 node would use: it reads rt/map (reliable,
 * transient-local, as map_server's subscribers do), rt/drones/poses (sensor
 * data: best effort) and rt/clock, and checks what it reads.
 * Usage: ros2_subscriber DOMAIN WIDTH HEIGHT RESOLUTION DRONES. Exit 0 if all holds. */
#include "Nav.h"
#include "Clock.h"

#include <dds/dds.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(x) do { dds_return_t rc_ = (x); if (rc_ < 0) { fprintf(stderr, "%s: %s\n", #x, dds_strretcode(rc_)); exit(1); } } while (0)

/* Waits up to 10 s for one valid sample on `reader` (its own waitset, so
 * data on the other readers does not wake it). */
static int take_one(dds_entity_t participant, dds_entity_t reader, void **sample, dds_sample_info_t *info) {
  dds_entity_t ws = dds_create_waitset(participant);
  CHECK(ws);
  CHECK(dds_waitset_attach(ws, dds_create_readcondition(reader, DDS_ANY_STATE), 0));
  int got = 0;
  for (int tries = 0; tries < 100 && !got; tries++) {
    CHECK(dds_waitset_wait(ws, NULL, 0, DDS_MSECS(100)));
    dds_return_t n = dds_take(reader, sample, info, 1, 1);
    CHECK(n);
    if (n == 1 && info->valid_data) got = 1;
    else if (n == 1) CHECK(dds_return_loan(reader, sample, 1));
  }
  CHECK(dds_delete(ws));
  return got;
}

int main(int argc, char **argv) {
  if (argc != 6) { fprintf(stderr, "usage: %s DOMAIN WIDTH HEIGHT RESOLUTION DRONES\n", argv[0]); return 2; }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const uint32_t width = (uint32_t)atoi(argv[2]), height = (uint32_t)atoi(argv[3]);
  const float resolution = (float)atof(argv[4]);
  const uint32_t drones = (uint32_t)atoi(argv[5]);
  dds_entity_t p = dds_create_participant(domain, NULL, NULL);
  CHECK(p);
  dds_qos_t *latched = dds_create_qos(), *sensor = dds_create_qos();
  dds_qset_reliability(latched, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(latched, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(latched, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_reliability(sensor, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(sensor, DDS_HISTORY_KEEP_LAST, 5);
  dds_entity_t tmap = dds_create_topic(p, &nav_msgs_msg_dds__OccupancyGrid__desc, "rt/map", NULL, NULL);
  dds_entity_t tposes = dds_create_topic(p, &geometry_msgs_msg_dds__PoseArray__desc, "rt/drones/poses", NULL, NULL);
  dds_entity_t tclock = dds_create_topic(p, &rosgraph_msgs_msg_dds__Clock__desc, "rt/clock", NULL, NULL);
  CHECK(tmap); CHECK(tposes); CHECK(tclock);
  dds_entity_t rmap = dds_create_reader(p, tmap, latched, NULL);
  dds_entity_t rposes = dds_create_reader(p, tposes, sensor, NULL);
  dds_entity_t rclock = dds_create_reader(p, tclock, sensor, NULL);
  CHECK(rmap); CHECK(rposes); CHECK(rclock);
  int ok = 1;
  void *s = NULL;
  dds_sample_info_t info;
  if (!take_one(p, rmap, &s, &info)) { fprintf(stderr, "no rt/map\n"); return 1; }
  const nav_msgs_msg_dds__OccupancyGrid_ *m = s;
  uint32_t occupied = 0, bad = 0;
  for (uint32_t i = 0; i < m->data._length; i++) {
    if (m->data._buffer[i] == 100) occupied++;
    else if (m->data._buffer[i] != 0) bad++;
  }
  printf("rt/map: %ux%u cells of %.2f m, frame '%s', %u occupied\n", m->info.width, m->info.height, m->info.resolution, m->header.frame_id, occupied);
  if (m->info.width != width || m->info.height != height || fabsf(m->info.resolution - resolution) > 1e-6f) ok = 0;
  if (m->data._length != width * height || bad != 0 || occupied == 0 || strcmp(m->header.frame_id, "map") != 0) ok = 0;
  if (m->info.origin.orientation.w != 1.0) ok = 0;
  CHECK(dds_return_loan(rmap, &s, 1));
  s = NULL;
  if (!take_one(p, rposes, &s, &info)) { fprintf(stderr, "no rt/drones/poses\n"); return 1; }
  const geometry_msgs_msg_dds__PoseArray_ *pa = s;
  printf("rt/drones/poses: %u poses, frame '%s'\n", pa->poses._length, pa->header.frame_id);
  if (pa->poses._length != drones || strcmp(pa->header.frame_id, "map") != 0) ok = 0;
  for (uint32_t i = 0; i < pa->poses._length; i++) {
    const geometry_msgs_msg_dds__Quaternion_ *q = &pa->poses._buffer[i].orientation;
    if (fabs(q->x * q->x + q->y * q->y + q->z * q->z + q->w * q->w - 1.0) > 1e-9) ok = 0;
  }
  CHECK(dds_return_loan(rposes, &s, 1));
  s = NULL;
  if (!take_one(p, rclock, &s, &info)) { fprintf(stderr, "no rt/clock\n"); return 1; }
  const rosgraph_msgs_msg_dds__Clock_ *c = s;
  printf("rt/clock: %d.%09u s\n", c->clock.sec, c->clock.nanosec);
  if (c->clock.nanosec >= 1000000000u) ok = 0;
  CHECK(dds_return_loan(rclock, &s, 1));
  dds_delete_qos(latched);
  dds_delete_qos(sensor);
  CHECK(dds_delete(p));
  if (!ok) fprintf(stderr, "FAIL: a ROS 2 sample does not hold what it should\n");
  return ok ? 0 : 1;
}
