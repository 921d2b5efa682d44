"""sessions.exclusion_reasons and sessions.included, stored at completion; study_states (paused)

Revision ID: 0004_study_targets
Revises: 0003_payments
Create Date: 2026-12-17 01:30:00
"""
from alembic import op
import sqlalchemy as sa


revision = '0004_study_targets'
down_revision = '0003_payments'
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table('sessions', schema=None) as batch_op:
        batch_op.add_column(sa.Column('exclusion_reasons', sa.JSON(), nullable=True))
        batch_op.add_column(sa.Column('included', sa.Boolean(), nullable=True))
    op.create_table(
        'study_states',
        sa.Column('study_id', sa.String(length=100), nullable=False),
        sa.Column('paused', sa.Boolean(), nullable=False),
        sa.Column('changed_at', sa.DateTime(timezone=True), nullable=False),
        sa.PrimaryKeyConstraint('study_id'),
    )


def downgrade() -> None:
    op.drop_table('study_states')
    with op.batch_alter_table('sessions', schema=None) as batch_op:
        batch_op.drop_column('included')
        batch_op.drop_column('exclusion_reasons')
