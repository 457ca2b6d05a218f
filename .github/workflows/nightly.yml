# Nightly: recompute the MIT-object bounds from scratch and fail on any change
# against the committed tables/mit.h5 (make nightly; report in the job log).
name: nightly
on:
  schedule:
    - cron: "17 3 * * *"
  workflow_dispatch: {}
jobs:
  nightly:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 90
    steps:
      - run: apt-get update -qq && apt-get install -y -qq git make sudo
      - uses: actions/checkout@v4
      - run: make nightly
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: nightly-report
          path: build/nightly/report.txt
