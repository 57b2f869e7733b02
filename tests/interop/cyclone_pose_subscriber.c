/* Reads afford::msg::PoseStamped samples with Cyclone DDS and prints one line per sample:
 *   seq frame_id x y z qx qy qz qw
 * Usage: cyclone_pose_subscriber TOPIC COUNT TIMEOUT_S (domain id from AFFORD_DOMAIN).
 * Exit 0 when COUNT samples were read, 1 on timeout, 2 on a DDS error. */
#include <stdio.h>
#include <stdlib.h>

#include "common.h"
#include "dds/dds.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s TOPIC COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const char* env = getenv("AFFORD_DOMAIN");
  const dds_domainid_t domain = env ? (dds_domainid_t)atoi(env) : 0;
  const int count = atoi(argv[2]);
  const double timeout_s = atof(argv[3]);
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  dds_entity_t topic =
      dds_create_topic(participant, &afford_msg_PoseStamped_desc, argv[1], NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "dds_create_topic: %s\n", dds_strretcode(-topic));
    return 2;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "dds_create_reader: %s\n", dds_strretcode(-reader));
    return 2;
  }
  dds_entity_t ws = dds_create_waitset(participant);
  dds_entity_t rc = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(ws, rc, reader);
  int got = 0;
  const dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  while (got < count && dds_time() < deadline) {
    dds_waitset_wait_until(ws, NULL, 0, deadline);
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    while (got < count) {
      int n = dds_take(reader, samples, info, 1, 1);
      if (n <= 0) break;
      if (info[0].valid_data) {
        const afford_msg_PoseStamped* p = (const afford_msg_PoseStamped*)samples[0];
        printf("%llu %s %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", (unsigned long long)p->header.seq,
               p->header.frame_id, p->pose.position.x, p->pose.position.y, p->pose.position.z,
               p->pose.orientation.x, p->pose.orientation.y, p->pose.orientation.z,
               p->pose.orientation.w);
        fflush(stdout);
        ++got;
      }
      dds_return_loan(reader, samples, n);
    }
  }
  dds_delete(participant);
  if (got < count) {
    fprintf(stderr, "timeout: %d of %d samples\n", got, count);
    return 1;
  }
  return 0;
}
