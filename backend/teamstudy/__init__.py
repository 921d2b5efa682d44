"""teamstudy: crowdsourced studies of robot teammates."""
