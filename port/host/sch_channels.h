/*
 * sch_channels.h - the LCM channels of INTERFACES.md (host side only).
 */
#ifndef SCH_CHANNELS_H
#define SCH_CHANNELS_H

#define SCH_CH_IMU_CONFIG "SELFCAL_IMU_CONFIG"
#define SCH_CH_IMU_RAW "SELFCAL_IMU_RAW"
#define SCH_CH_TEMPERATURE "SELFCAL_TEMPERATURE"
#define SCH_CH_TURNTABLE "SELFCAL_TURNTABLE"
#define SCH_CH_TRUTH "SELFCAL_TRUTH"
#define SCH_CH_ESTIMATE "SELFCAL_ESTIMATE"
#define SCH_CH_CONTROL "SELFCAL_CONTROL"

/* What a calibrator listens to (a POSIX extended regex, anchored by LCM). */
#define SCH_CH_CALIBRATOR_INPUT \
    "SELFCAL_(IMU_CONFIG|IMU_RAW|TEMPERATURE|TURNTABLE|TRUTH|CONTROL)"

/* LCM's default URL when neither a URL nor $LCM_DEFAULT_URL is given. */
#define SCH_LCM_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

#endif /* SCH_CHANNELS_H */
