/* An independent DDS program (Cyclone DDS, C) for Canopy's interoperability tests.
 * Its types come from Canopy's IDL rewritten to ROS 2's DDS names by idl_codegen.py
 * and compiled by Cyclone's idlc, so nothing here shares code with Canopy.
 *
 *   cyclone_peer expect-imu-odom TIMEOUT_S   receive rt/imu and rt/odom, check every field
 *   cyclone_peer publish-string TEXT COUNT   publish std_msgs/msg/String on rt/chatter at 10 Hz
 *   cyclone_peer publish-imu COUNT           publish the expected Imu on rt/cyclone_imu at 10 Hz
 * The domain is ROS_DOMAIN_ID; CYCLONEDDS_URI should keep it on loopback. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "nav_msgs/msg/Odometry.h"
#include "sensor_msgs/msg/Imu.h"
#include "std_msgs/msg/String.h"

static int failures = 0;

static void expect_double(const char* field, double got, double want) {
  if (got != want) {
    printf("MISMATCH %s: got %.17g, want %.17g\n", field, got, want);
    failures++;
  }
}
static void expect_long(const char* field, long long got, long long want) {
  if (got != want) {
    printf("MISMATCH %s: got %lld, want %lld\n", field, got, want);
    failures++;
  }
}
static void expect_string(const char* field, const char* got, const char* want) {
  if (got == NULL || strcmp(got, want) != 0) {
    printf("MISMATCH %s: got '%s', want '%s'\n", field, got ? got : "(null)", want);
    failures++;
  }
}

/* The values tests/interop/interop_test.cpp publishes. */
static void fill_expected_imu(sensor_msgs_msg_dds__Imu_* m) {
  memset(m, 0, sizeof *m);
  m->header.stamp.sec = 12;
  m->header.stamp.nanosec = 345;
  m->header.frame_id = "imu_link";
  m->orientation.x = 0.1; m->orientation.y = 0.2; m->orientation.z = 0.3; m->orientation.w = 0.9;
  m->angular_velocity.x = 1; m->angular_velocity.y = 2; m->angular_velocity.z = 3;
  m->linear_acceleration.x = 4; m->linear_acceleration.y = 5; m->linear_acceleration.z = 6;
  for (int i = 0; i < 9; i++) {
    m->orientation_covariance[i] = i + 0.5;
    m->angular_velocity_covariance[i] = 10 + i;
    m->linear_acceleration_covariance[i] = 20 + i;
  }
}

static void check_imu(const sensor_msgs_msg_dds__Imu_* got) {
  sensor_msgs_msg_dds__Imu_ want;
  fill_expected_imu(&want);
  char field[64];
  expect_long("header.stamp.sec", got->header.stamp.sec, want.header.stamp.sec);
  expect_long("header.stamp.nanosec", got->header.stamp.nanosec, want.header.stamp.nanosec);
  expect_string("header.frame_id", got->header.frame_id, want.header.frame_id);
  expect_double("orientation.x", got->orientation.x, want.orientation.x);
  expect_double("orientation.y", got->orientation.y, want.orientation.y);
  expect_double("orientation.z", got->orientation.z, want.orientation.z);
  expect_double("orientation.w", got->orientation.w, want.orientation.w);
  expect_double("angular_velocity.x", got->angular_velocity.x, want.angular_velocity.x);
  expect_double("angular_velocity.y", got->angular_velocity.y, want.angular_velocity.y);
  expect_double("angular_velocity.z", got->angular_velocity.z, want.angular_velocity.z);
  expect_double("linear_acceleration.x", got->linear_acceleration.x, want.linear_acceleration.x);
  expect_double("linear_acceleration.y", got->linear_acceleration.y, want.linear_acceleration.y);
  expect_double("linear_acceleration.z", got->linear_acceleration.z, want.linear_acceleration.z);
  for (int i = 0; i < 9; i++) {
    snprintf(field, sizeof field, "orientation_covariance[%d]", i);
    expect_double(field, got->orientation_covariance[i], want.orientation_covariance[i]);
    snprintf(field, sizeof field, "angular_velocity_covariance[%d]", i);
    expect_double(field, got->angular_velocity_covariance[i], want.angular_velocity_covariance[i]);
    snprintf(field, sizeof field, "linear_acceleration_covariance[%d]", i);
    expect_double(field, got->linear_acceleration_covariance[i], want.linear_acceleration_covariance[i]);
  }
}

static void check_odometry(const nav_msgs_msg_dds__Odometry_* got) {
  char field[64];
  expect_long("header.stamp.sec", got->header.stamp.sec, 7);
  expect_long("header.stamp.nanosec", got->header.stamp.nanosec, 8);
  expect_string("header.frame_id", got->header.frame_id, "world");
  expect_string("child_frame_id", got->child_frame_id, "body");
  expect_double("pose.pose.position.x", got->pose.pose.position.x, 1.5);
  expect_double("pose.pose.position.y", got->pose.pose.position.y, -2.5);
  expect_double("pose.pose.position.z", got->pose.pose.position.z, 3.25);
  expect_double("pose.pose.orientation.x", got->pose.pose.orientation.x, 0);
  expect_double("pose.pose.orientation.y", got->pose.pose.orientation.y, 0);
  expect_double("pose.pose.orientation.z", got->pose.pose.orientation.z, 0.6);
  expect_double("pose.pose.orientation.w", got->pose.pose.orientation.w, 0.8);
  expect_double("twist.twist.linear.x", got->twist.twist.linear.x, 0.1);
  expect_double("twist.twist.linear.y", got->twist.twist.linear.y, 0.2);
  expect_double("twist.twist.linear.z", got->twist.twist.linear.z, 0.3);
  expect_double("twist.twist.angular.x", got->twist.twist.angular.x, -1);
  expect_double("twist.twist.angular.y", got->twist.twist.angular.y, -2);
  expect_double("twist.twist.angular.z", got->twist.twist.angular.z, -3);
  for (int i = 0; i < 36; i++) {
    snprintf(field, sizeof field, "pose.covariance[%d]", i);
    expect_double(field, got->pose.covariance[i], i * 0.25);
    snprintf(field, sizeof field, "twist.covariance[%d]", i);
    expect_double(field, got->twist.covariance[i], -i);
  }
}

static dds_entity_t reliable_reader(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name) {
  dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return reader;
}

static dds_entity_t reliable_writer(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name) {
  dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_entity_t writer = dds_create_writer(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return writer;
}

static int wait_matched(dds_entity_t writer, int seconds) {
  for (int i = 0; i < seconds * 50; i++) {
    dds_publication_matched_status_t status;
    dds_get_publication_matched_status(writer, &status);
    if (status.current_count > 0) return 1;
    dds_sleepfor(DDS_MSECS(20));
  }
  return 0;
}

static int expect_imu_odom(dds_entity_t participant, int timeout_s) {
  dds_entity_t imu_reader = reliable_reader(participant, &sensor_msgs_msg_dds__Imu__desc, "rt/imu");
  dds_entity_t odom_reader = reliable_reader(participant, &nav_msgs_msg_dds__Odometry__desc, "rt/odom");
  int got_imu = 0, got_odom = 0;
  for (int i = 0; i < timeout_s * 100 && !(got_imu && got_odom); i++) {
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    if (!got_imu && dds_take(imu_reader, samples, &info, 1, 1) > 0 && info.valid_data) {
      check_imu(samples[0]);
      got_imu = 1;
      printf("imu received\n");
      dds_return_loan(imu_reader, samples, 1);
    }
    samples[0] = NULL;
    if (!got_odom && dds_take(odom_reader, samples, &info, 1, 1) > 0 && info.valid_data) {
      check_odometry(samples[0]);
      got_odom = 1;
      printf("odom received\n");
      dds_return_loan(odom_reader, samples, 1);
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  if (!got_imu) printf("no imu received within %d s\n", timeout_s);
  if (!got_odom) printf("no odom received within %d s\n", timeout_s);
  printf("%d mismatches\n", failures);
  return got_imu && got_odom && failures == 0 ? 0 : 1;
}

static int publish_at_10hz(dds_entity_t writer, const void* sample, int count) {
  if (!wait_matched(writer, 10)) printf("no reader matched within 10 s; publishing anyway\n");
  for (int i = 0; i < count; i++) {
    if (dds_write(writer, sample) != DDS_RETCODE_OK) {
      printf("dds_write failed\n");
      return 1;
    }
    dds_sleepfor(DDS_MSECS(100));
  }
  return 0;
}

int main(int argc, char** argv) {
  const char* domain_text = getenv("ROS_DOMAIN_ID");
  const dds_domainid_t domain = domain_text ? (dds_domainid_t)atoi(domain_text) : 0;
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    printf("cannot create a Cyclone DDS participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  int status = 2;
  if (argc == 3 && strcmp(argv[1], "expect-imu-odom") == 0) {
    status = expect_imu_odom(participant, atoi(argv[2]));
  } else if (argc == 4 && strcmp(argv[1], "publish-string") == 0) {
    std_msgs_msg_dds__String_ message = {argv[2]};
    status = publish_at_10hz(reliable_writer(participant, &std_msgs_msg_dds__String__desc, "rt/chatter"), &message,
                             atoi(argv[3]));
  } else if (argc == 3 && strcmp(argv[1], "publish-imu") == 0) {
    sensor_msgs_msg_dds__Imu_ imu;
    fill_expected_imu(&imu);
    status = publish_at_10hz(reliable_writer(participant, &sensor_msgs_msg_dds__Imu__desc, "rt/cyclone_imu"), &imu,
                             atoi(argv[2]));
  } else {
    printf("usage: cyclone_peer expect-imu-odom TIMEOUT_S | publish-string TEXT COUNT | publish-imu COUNT\n");
  }
  dds_delete(participant);
  fflush(stdout);
  return status;
}
